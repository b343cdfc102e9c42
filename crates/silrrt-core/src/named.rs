//! Enums with one fixed kebab-case name per variant, as the command line,
//! scene files and tables spell them (`2d`, `birrt-star`, `test-complex`).
//!
//! The command line builds its value parsers from [`Named`] ([`parser`],
//! with the `clap` feature), so the libraries' types need no
//! argument-parsing crate of their own.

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

/// The clap value parser of a [`Named`] enum (`--env 2d`, `--draws paper`):
/// `--help` lists the names, and a bad value is refused with them.
#[cfg(feature = "clap")]
pub fn parser<T: Named + Send + Sync + Clone>() -> NamedParser<T> {
    NamedParser(std::marker::PhantomData)
}

/// See [`parser`].
#[cfg(feature = "clap")]
#[derive(Clone)]
pub struct NamedParser<T>(std::marker::PhantomData<T>);

#[cfg(feature = "clap")]
impl<T: Named + Send + Sync + Clone> clap::builder::TypedValueParser for NamedParser<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        use clap::error::{ContextKind, ContextValue, ErrorKind};
        let text = value.to_string_lossy();
        T::from_name(&text).ok_or_else(|| {
            let mut err = clap::Error::new(ErrorKind::InvalidValue).with_cmd(cmd);
            if let Some(arg) = arg {
                err.insert(
                    ContextKind::InvalidArg,
                    ContextValue::String(arg.to_string()),
                );
            }
            err.insert(
                ContextKind::InvalidValue,
                ContextValue::String(text.into_owned()),
            );
            err.insert(
                ContextKind::ValidValue,
                ContextValue::Strings(T::names().into_iter().map(String::from).collect()),
            );
            err
        })
    }

    fn possible_values(
        &self,
    ) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        Some(Box::new(
            T::names()
                .into_iter()
                .map(clap::builder::PossibleValue::new),
        ))
    }
}
