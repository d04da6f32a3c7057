//! Enums with public names: each variant's name (the CLI's and the page's spelling) is written
//! once, in [`named_enum!`], and serde, `name()`, `from_name()`, `ALL` and the generated
//! TypeScript declarations (ts-rs, in tests) all take it from there.

/// Declares a fieldless enum whose variants have public names (`Variant = "name"`), with
/// `serde::Serialize` by name, `name()`, `from_name()`, `names()`, `ALL`, `Display`, and in this
/// crate's native unit tests `ts_rs::TS` (a string union). For this crate's own enums: it names
/// `serde` and `ts_rs` as this crate sees them.
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $( $(#[$variant_meta:meta])* $variant:ident = $text:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
        #[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
        $vis enum $name {
            $( $(#[$variant_meta])* #[serde(rename = $text)] $variant ),+
        }

        impl $name {
            /// Every variant, in declaration order.
            pub const ALL: &'static [Self] = &[$(Self::$variant),+];

            /// The public name (CLI, JSON, the page).
            pub const fn name(self) -> &'static str {
                match self {
                    $(Self::$variant => $text),+
                }
            }

            /// The variant named `text` (exactly as [`Self::name`] spells it).
            pub fn from_name(text: &str) -> Option<Self> {
                match text {
                    $($text => Some(Self::$variant),)+
                    _ => None,
                }
            }

            /// Every name, in declaration order.
            pub fn names() -> impl Iterator<Item = &'static str> {
                Self::ALL.iter().map(|v| v.name())
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

#[cfg(test)]
mod tests {
    named_enum! {
        /// A colour.
        pub enum Colour {
            /// Light red.
            Red = "red",
            DarkBlue = "dark_blue",
        }
    }

    #[test]
    fn one_spelling_serves_every_use() {
        assert_eq!(Colour::DarkBlue.name(), "dark_blue");
        assert_eq!(Colour::from_name("red"), Some(Colour::Red));
        assert_eq!(Colour::from_name("Red"), None);
        assert_eq!(Colour::names().collect::<Vec<_>>(), ["red", "dark_blue"]);
        assert_eq!(Colour::DarkBlue.to_string(), "dark_blue");
        assert_eq!(Colour::ALL, &[Colour::Red, Colour::DarkBlue]);
    }
}
