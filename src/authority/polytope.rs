//! The attainable moment set as a polytope: its vertices and facets, from the convex
//! hull (the `chull` crate, in its exact-arithmetic form) of the images of the slice
//! vertices, and its volume.
//!
//! The hull is taken on the points scaled to unit size and rounded to a grid of ε (what
//! `chull`'s exact wrapper does); points that are coplanar in exact arithmetic may come
//! out a few ε off their plane, so the hull's triangles can include slivers. The
//! facets are therefore not read off the triangles: each triangle's outward normal u is
//! a candidate, the support function gives its exact offset h(u), and u is a facet
//! normal when the points on the plane u·m = h(u) span a plane (three or more points
//! not on one line); a sliver's normal touches the set only at an edge or a vertex and
//! is dropped. A vertex is a point on facets whose normals span the space.

use super::AttainableSet;
use crate::error::{Error, Result};
use nalgebra::{Matrix3, Vector3};

/// Two points closer than this fraction of the set's size are one point, and a point
/// this close to a facet's plane lies on it: far above the few-ε scatter of points
/// computed by different sums (≈ 1e−15), far below any moment a controller resolves.
const ON: f64 = 1e-9;

/// One facet: the plane n·m = offset with n the outward unit normal.
#[derive(Debug, Clone, PartialEq)]
pub struct Facet {
    /// Outward unit normal in (roll, pitch, yaw) moment space.
    pub normal: Vector3<f64>,
    /// h(normal), N·m: the signed distance of the plane from the zero moment.
    pub offset: f64,
    /// Indices into [`Polytope::vertices`], counter-clockwise seen from outside.
    pub vertices: Vec<usize>,
}

/// The attainable moment set as a polytope.
#[derive(Debug, Clone, PartialEq)]
pub struct Polytope {
    /// Its vertices (roll, pitch, yaw), N·m.
    pub vertices: Vec<Vector3<f64>>,
    /// Its facets (none for a set shrunk to a point).
    pub facets: Vec<Facet>,
    /// Its volume, N³·m³, from the facets in their canonical order (so that it is the
    /// same number on every run).
    pub volume: f64,
    /// The hull crate's volume from its triangles, N³·m³: equal to `volume` to
    /// round-off, but summed in the crate's order, which varies between runs in its
    /// last digits.
    pub hull_volume: f64,
    /// True when the zero moment is inside.
    pub zero_inside: bool,
}

impl Polytope {
    /// The polytope of `set`.
    pub fn of(set: &AttainableSet) -> Result<Polytope> {
        let mut points: Vec<Vector3<f64>> = Vec::new();
        let raw: Vec<Vector3<f64>> = set.slice_vertices().iter().map(|w| set.moment(w)).collect();
        let size = raw.iter().map(|p| p.amax()).fold(0.0, f64::max);
        for p in raw {
            if !points.iter().any(|q| (q - p).amax() <= ON * size) {
                points.push(p);
            }
        }
        let Some(&first) = points.first() else {
            return Err(Error::internal(
                "a feasible collective gave a slice without vertices",
            ));
        };
        if points.len() == 1 || size == 0.0 {
            return Ok(Polytope {
                vertices: vec![first],
                facets: Vec::new(),
                volume: 0.0,
                hull_volume: 0.0,
                zero_inside: set.zero_inside(),
            });
        }
        let scaled: Vec<Vec<f64>> = points
            .iter()
            .map(|p| (p / size).iter().copied().collect())
            .collect();
        // Every coordinate is finite and at most 1 in magnitude here, so the crate's
        // conversion to integers cannot fail.
        let hull = chull::ConvexHullWrapper::try_new(&scaled, None).map_err(|e| {
            Error::internal(format!(
                "convex hull of the {} moment points of `{}`: {e} (a full-rank frame's set is three-dimensional)",
                points.len(),
                set.frame()
            ))
        })?;
        let hull_volume = hull.volume().abs() * size.powi(3);
        let (hull_points, triangles) = hull.vertices_indices();
        let hull_points: Vec<Vector3<f64>> = hull_points
            .iter()
            .map(|p| Vector3::new(p[0], p[1], p[2]) * size)
            .collect();
        let centre = hull_points.iter().sum::<Vector3<f64>>() / hull_points.len() as f64;
        // Candidate facet normals, largest triangle first (its normal is the most
        // accurate of its plane's).
        let mut candidates: Vec<(f64, Vector3<f64>)> = triangles
            .chunks(3)
            .filter_map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| hull_points[i]);
                let n = (b - a).cross(&(c - a));
                let area = n.norm();
                (area > 0.0).then(|| {
                    let u = n / area;
                    let out = ((a + b + c) / 3.0 - centre).dot(&u);
                    (area, if out >= 0.0 { u } else { -u })
                })
            })
            .collect();
        candidates.sort_by(|x, y| y.0.total_cmp(&x.0));
        let mut planes: Vec<(Vector3<f64>, f64, Vec<usize>)> = Vec::new();
        for (_, u) in candidates {
            let h = set.support(&u)?.value;
            let on: Vec<usize> = (0..points.len())
                .filter(|&i| (u.dot(&points[i]) - h).abs() <= ON * size)
                .collect();
            if affine_rank(&on.iter().map(|&i| points[i]).collect::<Vec<_>>(), size) < 2 {
                continue;
            }
            if planes.iter().any(|(_, _, o)| *o == on) {
                continue;
            }
            planes.push((u, h, on));
        }
        // A plane through only part of another's points is a sliver's near-copy of it.
        let keep: Vec<bool> = planes
            .iter()
            .map(|(_, _, on)| {
                !planes
                    .iter()
                    .any(|(_, _, o)| o.len() > on.len() && on.iter().all(|i| o.contains(i)))
            })
            .collect();
        let planes: Vec<_> = planes
            .into_iter()
            .zip(keep)
            .filter_map(|(p, k)| k.then_some(p))
            .collect();
        // Vertices: points on facets whose normals span the space.
        let mut index = vec![usize::MAX; points.len()];
        let mut vertices = Vec::new();
        for (i, p) in points.iter().enumerate() {
            let normals: Vec<Vector3<f64>> = planes
                .iter()
                .filter(|(_, _, on)| on.contains(&i))
                .map(|(u, _, _)| *u)
                .collect();
            if rank(&normals) == 3 {
                index[i] = vertices.len();
                vertices.push(*p);
            }
        }
        // Canonical facets: vertices from the smallest index, counter-clockwise; the
        // normal by Newell's formula over them and the offset from the support function,
        // so that nothing depends on the order of the crate's triangles.
        let mut facets = Vec::new();
        for (candidate, _, on) in planes {
            let mut ids: Vec<usize> = on
                .into_iter()
                .filter(|&i| index[i] != usize::MAX)
                .map(|i| index[i])
                .collect();
            ids.sort_unstable();
            order_around(&mut ids, &vertices, &candidate);
            let newell: Vector3<f64> = (0..ids.len())
                .map(|k| vertices[ids[k]].cross(&vertices[ids[(k + 1) % ids.len()]]))
                .sum();
            let normal = if newell.norm() > 0.0 {
                newell.normalize()
            } else {
                candidate
            };
            let offset = set.support(&normal)?.value;
            facets.push(Facet {
                normal,
                offset,
                vertices: ids,
            });
        }
        facets.sort_by(|a, b| a.vertices.cmp(&b.vertices));
        let mut poly = Polytope {
            vertices,
            facets,
            volume: 0.0,
            hull_volume,
            zero_inside: set.zero_inside(),
        };
        poly.volume = poly.volume_from_facets();
        Ok(poly)
    }

    /// The radius of the largest ball about the zero moment inside the set (the
    /// isotropic authority), N·m: the smallest facet offset; 0 for a point; `None` when
    /// the zero moment is outside.
    pub fn inscribed_radius(&self) -> Option<f64> {
        if !self.zero_inside {
            return None;
        }
        if self.facets.is_empty() {
            return Some(0.0);
        }
        // The offsets are ≥ 0 with 0 inside; a negative one is the round-off of 0.
        Some(
            self.facets
                .iter()
                .map(|f| f.offset)
                .fold(f64::INFINITY, f64::min)
                .max(0.0),
        )
    }

    /// The volume from the facets: V = (1/3) Σ offset · area (the divergence theorem
    /// with the origin as apex), N³·m³: [`Polytope::volume`].
    pub fn volume_from_facets(&self) -> f64 {
        self.facets
            .iter()
            .map(|f| {
                let v: Vec<Vector3<f64>> = f.vertices.iter().map(|&i| self.vertices[i]).collect();
                let twice_area: f64 = (0..v.len())
                    .map(|k| v[k].cross(&v[(k + 1) % v.len()]).dot(&f.normal))
                    .sum();
                f.offset * twice_area / 6.0
            })
            .sum()
    }

    /// True when `m` satisfies every facet's inequality (to 1e−9 of the set's size).
    pub fn contains(&self, m: &Vector3<f64>) -> bool {
        let size = self.vertices.iter().map(|p| p.amax()).fold(0.0, f64::max);
        if self.facets.is_empty() {
            return self.vertices.iter().any(|p| (p - m).amax() <= ON * size);
        }
        self.facets
            .iter()
            .all(|f| f.normal.dot(m) <= f.offset + ON * size)
    }
}

/// Rank of a set of vectors (relative to the largest).
fn rank(vectors: &[Vector3<f64>]) -> usize {
    if vectors.is_empty() {
        return 0;
    }
    let m = Matrix3::from_fn(|r, c| vectors.iter().map(|v| v[r] * v[c]).sum::<f64>());
    let sv = m.symmetric_eigenvalues();
    let top = sv.amax();
    sv.iter().filter(|&&s| s > 1e-12 * top).count()
}

/// Dimension of the affine hull of `points` (−1 for none), relative to `size`.
fn affine_rank(points: &[Vector3<f64>], size: f64) -> i32 {
    let Some(first) = points.first() else {
        return -1;
    };
    let d: Vec<Vector3<f64>> = points.iter().map(|p| p - first).collect();
    let longest = d.iter().map(|v| v.norm()).fold(0.0, f64::max);
    if longest <= ON * size {
        return 0;
    }
    rank(&d) as i32
}

/// Sorts the vertex ids of a facet counter-clockwise about its outward normal.
fn order_around(ids: &mut [usize], vertices: &[Vector3<f64>], normal: &Vector3<f64>) {
    if ids.is_empty() {
        return;
    }
    let c = ids.iter().map(|&i| vertices[i]).sum::<Vector3<f64>>() / ids.len() as f64;
    let e1 = (vertices[ids[0]] - c).normalize();
    let e2 = normal.cross(&e1);
    ids.sort_by(|&a, &b| {
        let angle = |i: usize| {
            let v = vertices[i] - c;
            v.dot(&e2).atan2(v.dot(&e1))
        };
        angle(a).total_cmp(&angle(b))
    });
}
