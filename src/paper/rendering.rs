//! The short printed form of an equation or a table value, as the report shows it.
//!
//! Only the paper module makes one (its constructors `fixed` and `computed` are
//! visible inside `src/paper/` alone), so a check outside it cannot type what the paper
//! prints.

use std::borrow::Cow;

/// A printed equation, sentence or table value as the misprint list shows it: short,
/// in Unicode, and only what the paper prints (the crate's correction stays with the
/// check). Each is defined under `src/paper/`, beside what it renders; its text is
/// private to the paper module, so no check can make one of its own. [`super::printed::renderings`]
/// lists them all.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rendering {
    text: Cow<'static, str>,
}

impl Rendering {
    pub(super) const fn fixed(text: &'static str) -> Self {
        Rendering {
            text: Cow::Borrowed(text),
        }
    }

    pub(super) fn computed(text: String) -> Self {
        Rendering {
            text: Cow::Owned(text),
        }
    }

    /// The rendering's text.
    pub fn text(&self) -> &str {
        &self.text
    }
}
