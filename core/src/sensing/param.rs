//! Parameter tables of the built-in fire algorithms: the row type
//! ([`Param`], [`Unit`]), the error of a value or specification
//! ([`ParamError`]), and the macro with which each algorithm declares its
//! parameters once (`fire_algorithm!`).
//!
//! A host command line (`--algorithm NAME:k=v,...`), the C interface and a
//! firmware all take the same names and are validated against the same
//! ranges. Values are SI (m, s, m/s); a host that reads `10ms` converts
//! before it sets. This module depends on no algorithm: the algorithms
//! import it, and `algorithm.rs` (the [`Algorithm`](super::Algorithm) enum)
//! imports them.

use super::AlgorithmKind;

/// The SI unit of a parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// Metre (a length: clearance, displacement).
    Metre,
    /// Second (a duration: window, inflation time).
    Second,
    /// Metre per second (a velocity change).
    MetrePerSecond,
}

impl Unit {
    /// The unit's symbol: `m`, `s` or `m/s`.
    pub const fn symbol(self) -> &'static str {
        match self {
            Unit::Metre => "m",
            Unit::Second => "s",
            Unit::MetrePerSecond => "m/s",
        }
    }
}

/// One row of an algorithm's parameter table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Param {
    /// Name, as written in `NAME:k=v` (lower case, ASCII).
    pub name: &'static str,
    /// SI unit of the value.
    pub unit: Unit,
    /// Default value, in `unit`.
    pub default: f32,
    /// Smallest valid value, in `unit` (inclusive).
    pub min: f32,
    /// Largest valid value, in `unit` (inclusive).
    pub max: f32,
    /// What the parameter is, in a few words.
    pub doc: &'static str,
}

impl Param {
    /// Whether `value` is finite and within `[min, max]`.
    pub fn accepts(&self, value: f32) -> bool {
        value.is_finite() && value >= self.min && value <= self.max
    }
}

/// A parameter or algorithm specification that cannot be used.
///
/// Its message ([`core::fmt::Display`]) lists the algorithm's parameter
/// table, so it is implemented in `algorithm.rs`, beside the tables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamError {
    /// The algorithm name is none of [`AlgorithmKind::ALL`].
    UnknownAlgorithm,
    /// The algorithm has no parameter of that name.
    UnknownParameter {
        /// The algorithm.
        algorithm: AlgorithmKind,
    },
    /// The value is not finite or outside the parameter's range.
    OutOfRange {
        /// The algorithm.
        algorithm: AlgorithmKind,
        /// The parameter's row: its name, unit and range.
        param: &'static Param,
        /// The value given, in the parameter's unit.
        value: f32,
    },
    /// The value's text could not be read as a number.
    InvalidValue {
        /// The algorithm.
        algorithm: AlgorithmKind,
        /// The parameter's row.
        param: &'static Param,
    },
    /// A `k=v` item without `=`, or an empty name.
    Syntax {
        /// The algorithm.
        algorithm: AlgorithmKind,
    },
}

/// Checks `value` against the row `param` of `kind`'s table.
pub(crate) fn check(
    kind: AlgorithmKind,
    param: &'static Param,
    value: f32,
) -> Result<f32, ParamError> {
    if param.accepts(value) {
        Ok(value)
    } else {
        Err(ParamError::OutOfRange {
            algorithm: kind,
            param,
            value,
        })
    }
}

/// Declares a built-in fire algorithm and its parameter table from one
/// list: the struct (its docs followed by the parameter table, rendered
/// from the list), the private index constants, `PARAMS`, `new` with its
/// range checks in table order, one accessor a parameter, `values` and
/// `set_index` (for [`Algorithm`](super::Algorithm)) and `Default`.
///
/// ```text
/// fire_algorithm! {
///     /// docs ...
///     pub struct Name: AlgorithmKind::Name {
///         params {
///             INDEX name: Unit = default (CORE_CONSTANT), min ..= max,
///                 "what it is" symbol "x" => accessor;
///             ...
///         }
///         state { field: Type = initial, ... }
///     }
/// }
/// ```
///
/// `(CORE_CONSTANT)` is optional: the default is then asserted at compile
/// time to equal that constant of the core (the evaluator's clearance, for
/// instance), so the table shows the number and cannot drift from it.
/// `symbol "x"` is optional: the equation's symbol, shown in the doc table
/// only. `state` holds the algorithm's working state, set to its initial
/// value by `new` and `Default`; [`FireAlgorithm::reset`](super::FireAlgorithm::reset)
/// is written by hand beside `decide`.
macro_rules! fire_algorithm {
    (@symbol Metre) => { "m" };
    (@symbol Second) => { "s" };
    (@symbol MetrePerSecond) => { "m/s" };
    (
        $(#[$doc:meta])*
        pub struct $name:ident: AlgorithmKind::$kind:ident {
            params {
                $(
                    $index:ident $param:ident: $unit:ident = $default:literal $(($core:path))?,
                        $min:literal ..= $max:literal, $what:literal $(symbol $symbol:literal)?
                        => $getter:ident;
                )+
            }
            state { $($(#[$field_doc:meta])* $field:ident: $field_ty:ty = $field_init:expr),* $(,)? }
        }
    ) => {
        /// The rows of the table, by index: `PARAMS[INDEX]`.
        #[allow(non_camel_case_types, clippy::upper_case_acronyms)]
        #[repr(usize)]
        enum ParamIndex {
            $($index),+
        }
        $(const $index: usize = ParamIndex::$index as usize;)+
        /// Rows in the table.
        const PARAM_COUNT: usize = [$(stringify!($index)),+].len();
        $($(const _: () = assert!(
            $core == $default,
            concat!("the default of `", stringify!($param), "` is not ", stringify!($core))
        );)?)+

        $(#[$doc])*
        ///
        /// # Parameters
        ///
        #[doc = concat!(
            "In table order: the order of [`", stringify!($name), "::new`]'s arguments, ",
            "of [`", stringify!($name), "::PARAMS`], and of the values on the replay link ",
            "and in the C interface. Ranges are inclusive."
        )]
        ///
        /// | parameter | unit | default | range | what |
        /// |---|---|---|---|---|
        $(#[doc = concat!(
            "| `", stringify!($param), "` | ", fire_algorithm!(@symbol $unit), " | ",
            stringify!($default), " | ", stringify!($min), " to ", stringify!($max), " | ",
            $what, $(", `", $symbol, "`",)? " |"
        )])+
        #[derive(Clone, Debug, PartialEq)]
        pub struct $name {
            p: [f32; PARAM_COUNT],
            $($(#[$field_doc])* $field: $field_ty,)*
        }

        impl $name {
            /// The parameter table (SI units).
            pub const PARAMS: [$crate::sensing::Param; PARAM_COUNT] = [$(
                $crate::sensing::Param {
                    name: stringify!($param),
                    unit: $crate::sensing::Unit::$unit,
                    default: $default,
                    min: $min,
                    max: $max,
                    doc: $what,
                },
            )+];

            #[doc = concat!(
                "`", stringify!($name), "` from its parameters in table order, SI units ",
                "(the accessors of the same names), each checked against [`",
                stringify!($name), "::PARAMS`]: the first one out of range is the error."
            )]
            pub fn new($($getter: f32),+) -> Result<Self, $crate::sensing::ParamError> {
                let table: &'static [$crate::sensing::Param; PARAM_COUNT] = &Self::PARAMS;
                let kind = $crate::sensing::AlgorithmKind::$kind;
                Ok(Self {
                    p: [$($crate::sensing::param::check(kind, &table[$index], $getter)?),+],
                    $($field: $field_init,)*
                })
            }

            $(
                #[doc = concat!(
                    "`", stringify!($param), "`, ", fire_algorithm!(@symbol $unit), ": ", $what, "."
                )]
                pub fn $getter(&self) -> f32 {
                    self.p[$index]
                }
            )+

            /// The values, in table order.
            pub(crate) fn values(&self) -> &[f32] {
                &self.p
            }

            /// Sets row `index` after checking its range; on an error
            /// nothing changes. The caller resets the algorithm.
            pub(crate) fn set_index(
                &mut self,
                index: usize,
                value: f32,
            ) -> Result<(), $crate::sensing::ParamError> {
                let kind = $crate::sensing::AlgorithmKind::$kind;
                let table: &'static [$crate::sensing::Param; PARAM_COUNT] = &Self::PARAMS;
                let (Some(param), Some(slot)) = (table.get(index), self.p.get_mut(index)) else {
                    return Err($crate::sensing::ParamError::UnknownParameter { algorithm: kind });
                };
                *slot = $crate::sensing::param::check(kind, param, value)?;
                Ok(())
            }
        }

        impl Default for $name {
            /// The table's defaults.
            fn default() -> Self {
                Self {
                    p: [$($default),+],
                    $($field: $field_init,)*
                }
            }
        }
    };
}
pub(crate) use fire_algorithm;

#[cfg(test)]
mod tests {
    use super::Unit;

    /// The doc tables are rendered from the same list as `PARAMS`; only the
    /// unit's symbol is written twice (the macro needs it as a literal).
    #[test]
    fn the_doc_tables_unit_symbols_are_the_units() {
        for (macro_symbol, unit) in [
            (fire_algorithm!(@symbol Metre), Unit::Metre),
            (fire_algorithm!(@symbol Second), Unit::Second),
            (
                fire_algorithm!(@symbol MetrePerSecond),
                Unit::MetrePerSecond,
            ),
        ] {
            assert_eq!(macro_symbol, unit.symbol());
        }
    }
}
