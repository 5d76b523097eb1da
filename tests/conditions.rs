//! The condition sweeps of the audit (quick configuration): the nominal point of every
//! row is the claim's verdict, every flip is bracketed by the verdicts either side
//! (re-flown on runs of their own), and the rows render as one table per claim.

use quadspec::audit::AuditConfig;
use quadspec::audit::conditions::{self, Condition, ConditionRow};
use quadspec::audit::setup::NamedConfig;
use quadspec::document::Block;

use super::audit::quick;

fn rows() -> &'static [ConditionRow] {
    &quick().condition_sweeps.rows
}

#[test]
fn every_claim_and_configuration_is_swept_and_its_nominal_point_is_its_verdict() {
    let r = quick();
    assert_eq!(
        rows().len(),
        Condition::ALL.len() * NamedConfig::ALL.len() * 4
    );
    for row in rows() {
        let claim = r.claims.iter().find(|c| c.id == row.claim).expect("claim");
        let nominal = claim
            .verdicts
            .iter()
            .find(|v| v.configuration == row.configuration.name())
            .expect("verdict");
        let p = row
            .nominal_point()
            .expect("the grid holds the nominal value");
        let what = format!("{} {}", row.claim, row.configuration.name());
        assert_eq!(p.verdict, nominal.verdict, "{what}");
        assert_eq!(p.admissible, nominal.admissibility.admissible, "{what}");
        assert_eq!(p.inadmissible, nominal.admissibility.reasons, "{what}");
        let grid = r
            .condition_sweeps
            .grids
            .iter()
            .find(|g| g.condition == row.condition)
            .expect("grid");
        let values: Vec<f64> = row.points.iter().map(|p| p.value).collect();
        assert_eq!(values, grid.values, "{what}");
        assert_eq!(row.sentence, row.sentence(), "{what}");
    }
}

#[test]
fn every_flip_is_bracketed_by_the_verdicts_either_side() {
    let cfg = AuditConfig::quick();
    let flips: usize = rows().iter().map(|r| r.flips.len()).sum();
    assert!(flips > 0, "the quick sweep has flips to check");
    for row in rows() {
        let what = format!("{} {}", row.claim, row.configuration.name());
        // Walking up the grid, the verdict in force changes only at a flip, from the
        // flip's lower verdict to its upper one.
        let mut in_force = row.points[0].verdict;
        let mut pending = row.flips.iter().peekable();
        for p in &row.points {
            while let Some(f) = pending.next_if(|f| f.at < p.value) {
                assert_eq!(f.below.verdict, in_force, "{what} at {}", f.at);
                in_force = f.above.verdict;
            }
            assert_eq!(p.verdict, in_force, "{what} at {}", p.value);
        }
        assert!(pending.next().is_none(), "{what}: a flip above the grid");
        for f in &row.flips {
            assert_ne!(f.below.verdict, f.above.verdict, "{what}");
            assert!(f.below.value < f.at && f.at < f.above.value, "{what}");
            assert!(f.above.value - f.below.value <= f.tolerance, "{what}");
            assert!(f.evaluations > 0, "{what}");
            for side in [&f.below, &f.above] {
                let fresh = conditions::decide(
                    row.configuration,
                    row.condition,
                    row.claim,
                    side.value,
                    &cfg,
                )
                .expect("decided");
                assert_eq!(&fresh, side, "{what} at {}", side.value);
            }
        }
    }
}

#[test]
fn each_swept_claim_renders_one_table_with_a_row_per_configuration() {
    let sweeps = &quick().condition_sweeps;
    for grid in &sweeps.grids {
        for id in &grid.claims {
            let Some(Block::Table(t)) = conditions::block(sweeps, id) else {
                panic!("{id}: no table");
            };
            assert_eq!(t.rows.len(), NamedConfig::ALL.len(), "{id}");
            assert_eq!(t.header.len(), grid.values.len() + 2, "{id}");
            assert!(t.rows.iter().all(|r| r.len() == t.header.len()), "{id}");
        }
    }
    assert!(conditions::block(sweeps, "C4").is_none());
}
