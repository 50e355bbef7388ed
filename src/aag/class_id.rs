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

use std::num::NonZeroU32;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Index of a class-candidate in a model base's class list (sorted
/// feature vectors: stable, and independent of input order). Serialised as
/// the bare number.
///
/// Stored as index + 1 in a [`NonZeroU32`], so that `Option<ClassId>` has a
/// niche and is 4 bytes like the index itself (a raw labelling
/// `Vec<Option<ClassId>>` is as compact as the hot loops' `Vec<ClassId>`,
/// and converting one to the other is a select per site). Order, hashing,
/// `Debug` and serialisation are those of the index.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(transparent)]
pub struct ClassId(NonZeroU32);

const _: () = assert!(std::mem::size_of::<Option<ClassId>>() == 4);

/// The largest index a class can have: `u32::MAX − 1` is [`MISSING`] and
/// `u32::MAX` does not fit the niche representation.
const LAST_INDEX: u32 = u32::MAX - 2;

/// The crate-private sentinel of the hot loops: a missing view in raw
/// labels, a site not yet labelled in a pass's working labels. Index
/// `u32::MAX − 1` is never a class (a model base has fewer classes than
/// sites, and [`ClassId::from_index`] refuses it); it is the largest
/// `ClassId`, as `u32::MAX` was the largest `u32` label.
pub(crate) const MISSING: ClassId = ClassId::new(u32::MAX - 1);

impl ClassId {
    /// The class of index `i`.
    ///
    /// # Panics
    ///
    /// If `i` is `u32::MAX`, which the representation reserves; use
    /// [`ClassId::from_index`] for an index that is not known to fit.
    pub const fn new(i: u32) -> Self {
        match NonZeroU32::new(i.wrapping_add(1)) {
            Some(n) => ClassId(n),
            None => panic!("class index u32::MAX is not representable"),
        }
    }

    /// The class at position `i` of a class list; `None` when `i` does not
    /// fit a class index (above `u32::MAX − 2`).
    pub fn from_index(i: usize) -> Option<Self> {
        u32::try_from(i)
            .ok()
            .filter(|&i| i <= LAST_INDEX)
            .map(ClassId::new)
    }

    /// The index as a number.
    pub const fn get(self) -> u32 {
        self.0.get() - 1
    }

    /// The index into a class list.
    pub const fn index(self) -> usize {
        self.get() as usize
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

impl Default for ClassId {
    /// Class 0.
    fn default() -> Self {
        ClassId::new(0)
    }
}

impl std::hash::Hash for ClassId {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.get().hash(state);
    }
}

impl std::fmt::Debug for ClassId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("ClassId").field(&self.get()).finish()
    }
}

impl Serialize for ClassId {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u32(self.get())
    }
}

impl<'de> Deserialize<'de> for ClassId {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let i = u32::deserialize(d)?;
        ClassId::from_index(i as usize).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "class index {i} is out of range (at most {LAST_INDEX})"
            ))
        })
    }
}

/// Whether any site of `labels` is [`MISSING`]. A fold without early exit,
/// which the compiler vectorises: `<[ClassId]>::contains` is a scalar loop
/// (std specialises it for primitive integers only), and the builder asks
/// this of every labelling it makes.
pub(crate) fn any_missing(labels: &[ClassId]) -> bool {
    labels.iter().fold(false, |any, &c| any | (c == MISSING))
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
    (0..n as u32).map(ClassId::new)
}

/// Test shorthand: the class of index `i`.
#[cfg(test)]
pub(crate) const fn c(i: u32) -> ClassId {
    ClassId::new(i)
}

/// Test shorthand: class ids from numbers (`MISSING.get()` is the
/// sentinel).
#[cfg(test)]
pub(crate) fn ids(xs: &[u32]) -> Vec<ClassId> {
    xs.iter().map(|&x| ClassId::new(x)).collect()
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
        assert_eq!(ClassId::from_index(MISSING.index()), None);
        assert_eq!(ClassId::from_index(7), Some(ClassId::new(7)));
        assert!(any_missing(&[c(1), MISSING, c(2)]));
        assert!(!any_missing(&[c(1), c(0), c(2)]));
        assert!(!any_missing(&[]));
    }

    #[test]
    fn the_niche_keeps_the_index_order_and_hash() {
        use std::hash::{BuildHasher, BuildHasherDefault};
        assert!(c(0) < c(1) && c(1) < MISSING);
        assert_eq!(ClassId::default(), c(0));
        assert_eq!(format!("{:?}", c(4)), "ClassId(4)");
        let h = BuildHasherDefault::<std::collections::hash_map::DefaultHasher>::default();
        assert_eq!(h.hash_one(c(9)), h.hash_one(9u32));
    }

    #[test]
    fn serialises_as_the_bare_number() {
        let s = serde_json::to_string(&vec![ClassId::new(0), ClassId::new(12)]).unwrap();
        assert_eq!(s, "[0,12]");
        let back: Vec<ClassId> = serde_json::from_str(&s).unwrap();
        assert_eq!(back, [ClassId::new(0), ClassId::new(12)]);
        let raw = vec![Some(ClassId::new(3)), None];
        assert_eq!(serde_json::to_string(&raw).unwrap(), "[3,null]");
        let back: Vec<Option<ClassId>> = serde_json::from_str("[3,null]").unwrap();
        assert_eq!(back, raw);
        let err = serde_json::from_str::<ClassId>("4294967295").unwrap_err();
        assert!(err.to_string().contains("out of range"), "{err}");
        assert!(serde_json::from_str::<ClassId>("-1").is_err());
    }
}
