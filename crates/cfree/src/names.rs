//! Typed choices that users pick by name: one macro writes the enum, its list of names and
//! the parse (`FromStr`) every edge uses (command line, Python, scene files), so the core
//! matches on variants and a name is looked up once, where it enters. Costs nothing at run
//! time: a choice is a one-byte `Copy` value.
//!
//! ```ignore
//! named_choice! {
//!     /// A doc comment.
//!     pub enum EngineKind("rng") {
//!         /// `lcg`
//!         Lcg = "lcg",
//!         Pcg64 = "pcg64" | "pcg",   // aliases after the name
//!     }
//! }
//! ```
//!
//! gives `EngineKind::ALL`, `EngineKind::NAMES` (the canonical names, in order),
//! `name()`, `Display`, `serde::Serialize` (as the name) and a `FromStr` whose error is
//! [`crate::Error::UnknownName`] with `what` = `"rng"` and the names as `expected`.

macro_rules! named_choice {
    (
        $(#[$meta:meta])*
        $vis:vis enum $T:ident($what:literal) {
            $( $(#[$vmeta:meta])* $V:ident = $name:literal $(| $alias:literal)* ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        $vis enum $T {
            $( $(#[$vmeta])* $V ),+
        }

        impl $T {
            /// Every choice, in the order of [`Self::NAMES`].
            pub const ALL: [$T; [$($name),+].len()] = [$($T::$V),+];
            /// The name of every choice, as [`Self::name`] gives it.
            pub const NAMES: [&'static str; [$($name),+].len()] = [$($name),+];

            /// The choice's name.
            pub const fn name(self) -> &'static str {
                match self {
                    $( $T::$V => $name ),+
                }
            }
        }

        impl std::fmt::Display for $T {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $T {
            type Err = $crate::Error;

            fn from_str(s: &str) -> $crate::Result<Self> {
                match s {
                    $( $name $(| $alias)* => Ok($T::$V), )+
                    _ => Err($crate::Error::UnknownName {
                        what: $what.into(),
                        name: s.into(),
                        expected: Self::NAMES.join(", "),
                    }),
                }
            }
        }

        impl serde::Serialize for $T {
            fn serialize<Ser: serde::Serializer>(&self, s: Ser) -> std::result::Result<Ser::Ok, Ser::Error> {
                s.serialize_str(self.name())
            }
        }
    };
}
