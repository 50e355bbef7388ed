//! [`ClassId`]: the index of a class-candidate in a model base's sorted
//! list 𝒞 (Section III-B), and the one representation of a missing view.
//!
//! At the API a site's raw label is an `Option<ClassId>`: `None` is a
//! missing view (`null` in a labels file), which belongs to no
//! class-candidate. Inside the builder's and the baselines' hot loops a
//! site's label is a plain `ClassId`, and the crate-private sentinel
//! [`MISSING`] stands for "missing view" (in the raw labels) or "not yet
//! labelled" (in a pass's working labels): one `u32` per site, no
//! discriminant to test. The sentinel never leaves the crate: every public
//! type holds `Option<ClassId>` where a view can be missing
//! ([`ClassId::observed`] converts at the boundary).

use serde::{Deserialize, Serialize};

/// Index of a class-candidate in a model base's class list (sorted
/// feature vectors: stable, and independent of input order). Serialised as
/// the bare number.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize, Deserialize,
)]
#[serde(transparent)]
#[repr(transparent)]
pub struct ClassId(u32);

/// The crate-private sentinel of the hot loops: a missing view in raw
/// labels, a site not yet labelled in a pass's working labels. `u32::MAX`
/// is never a class index (a model base has fewer classes than sites, and
/// [`ClassId::from_index`] refuses it).
pub(crate) const MISSING: ClassId = ClassId(u32::MAX);

impl ClassId {
    /// The class of index `i`.
    pub const fn new(i: u32) -> Self {
        ClassId(i)
    }

    /// The class at position `i` of a class list; `None` when `i` does not
    /// fit a class index (at least `u32::MAX`).
    pub fn from_index(i: usize) -> Option<Self> {
        u32::try_from(i)
            .ok()
            .filter(|&i| i != u32::MAX)
            .map(ClassId)
    }

    /// The index as a number.
    pub const fn get(self) -> u32 {
        self.0
    }

    /// The index into a class list.
    pub const fn index(self) -> usize {
        self.0 as usize
    }

    /// The sentinel as `None`: a hot loop's label at the API.
    pub(crate) fn observed(self) -> Option<ClassId> {
        (self != MISSING).then_some(self)
    }

    /// `None` as the sentinel: an API label inside a hot loop.
    pub(crate) fn or_missing(c: Option<ClassId>) -> ClassId {
        c.unwrap_or(MISSING)
    }
}

impl std::fmt::Display for ClassId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

/// A site's label as the metrics read it: a class, or none for a
/// missing view. Implemented by [`ClassId`] (cleaned labels, never
/// missing) and `Option<ClassId>` (raw labels), so one function measures
/// both.
pub trait SiteLabel: Copy {
    /// The class, `None` for a missing view.
    fn class(self) -> Option<ClassId>;
}

impl SiteLabel for ClassId {
    fn class(self) -> Option<ClassId> {
        Some(self)
    }
}

impl SiteLabel for Option<ClassId> {
    fn class(self) -> Option<ClassId> {
        self
    }
}

/// Class ids `0..n`.
pub(crate) fn class_range(n: usize) -> impl Iterator<Item = ClassId> + Clone {
    (0..n as u32).map(ClassId)
}

/// Test shorthand: the class of index `i`.
#[cfg(test)]
pub(crate) const fn c(i: u32) -> ClassId {
    ClassId(i)
}

/// Test shorthand: class ids from numbers (`u32::MAX` is the sentinel).
#[cfg(test)]
pub(crate) fn ids(xs: &[u32]) -> Vec<ClassId> {
    xs.iter().map(|&x| ClassId(x)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sentinel_is_none_at_the_api() {
        assert_eq!(MISSING.observed(), None);
        assert_eq!(ClassId::new(3).observed(), Some(ClassId::new(3)));
        assert_eq!(ClassId::or_missing(None), MISSING);
        assert_eq!(ClassId::from_index(u32::MAX as usize), None);
        assert_eq!(ClassId::from_index(7), Some(ClassId::new(7)));
    }

    #[test]
    fn serialises_as_the_bare_number() {
        let s = serde_json::to_string(&vec![ClassId::new(0), ClassId::new(12)]).unwrap();
        assert_eq!(s, "[0,12]");
        let back: Vec<ClassId> = serde_json::from_str(&s).unwrap();
        assert_eq!(back, [ClassId::new(0), ClassId::new(12)]);
    }
}
