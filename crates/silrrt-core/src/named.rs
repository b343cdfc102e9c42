//! Enums with one fixed kebab-case name per variant, as the command line,
//! scene files and tables spell them (`2d`, `birrt-star`, `test-complex`).
//!
//! The command line builds its value parsers from [`Named`], so the
//! libraries need no argument-parsing crate.

/// An enum whose variants have fixed names.
pub trait Named: Copy + Sized + 'static {
    /// Every variant, in the order they are listed to users.
    const ALL: &'static [Self];

    /// The variant's name.
    fn name(self) -> &'static str;

    /// The variant with this name.
    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|v| v.name() == name)
    }

    /// Every name, in [`Named::ALL`]'s order.
    fn names() -> Vec<&'static str> {
        Self::ALL.iter().map(|v| v.name()).collect()
    }
}
