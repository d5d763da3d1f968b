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
//! [`crate::Error::UnknownName`] with `what` = `"rng"` and the names as `expected`. Names
//! are matched as OMPL users write them too ([`normalize`]): case does not matter, `-`, `_`
//! and spaces are ignored, `*` reads "star" and `+` reads "p" (`RRTConnect`, `RRT*`,
//! `LazyPRM`, `xoshiro256++`), and OMPL's `geometric_` / `control_` prefixes are dropped.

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
                let key = $crate::names::normalize(s);
                let pick = |k: &str| match k {
                    $( $name $(| $alias)* => Some($T::$V), )+
                    _ => None,
                };
                // OMPL's Planner Arena names: `geometric_RRTConnect`, `control_RRT`.
                let found = pick(&key).or_else(|| {
                    ["geometric", "control"].iter().find_map(|p| key.strip_prefix(p).and_then(pick))
                });
                match found {
                    Some(v) => Ok(v),
                    None => Err($crate::Error::UnknownName {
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

/// A name as the choices are spelt: ASCII lowercase, without `-`, `_` and spaces, `*` as
/// "star" and `+` as "p" (so `RRT*` is `rrtstar`, `xoshiro256++` is `xoshiro256pp`).
pub(crate) fn normalize(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 4);
    for c in s.trim().chars() {
        match c {
            '-' | '_' | ' ' => {}
            '*' => out.push_str("star"),
            '+' => out.push('p'),
            c => out.push(c.to_ascii_lowercase()),
        }
    }
    out
}
