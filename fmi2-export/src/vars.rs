//! The variable table: the one source of truth from which the model
//! description is generated and against which every get/set is checked.

use serde::{Deserialize, Serialize};

/// Base type of a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum VarType {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
    /// fmi2String.
    String,
}

impl VarType {
    /// The element name in the model description.
    pub fn xml_name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

pub use fmi2_sys::{Causality, Initial, Variability};

/// Start value of a variable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    /// No start value (calculated variables).
    None,
    /// A number (Real, Integer and Boolean are all stored as f64).
    Num(f64),
    /// A string.
    Str(&'static str),
}

/// One scalar variable. Value references are the index in the table, so a
/// table built with [`crate::variables!`] cannot get them out of step.
#[derive(Clone, Copy, Debug)]
pub struct Var {
    /// Structured name (`env.hs`).
    pub name: &'static str,
    /// Description, written into the model description.
    pub description: &'static str,
    /// Base type.
    pub ty: VarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial` attribute, if written.
    pub initial: Option<Initial>,
    /// Start value.
    pub start: Start,
    /// Lower bound (inclusive), Real and Integer.
    pub min: Option<f64>,
    /// Upper bound (inclusive), Real and Integer.
    pub max: Option<f64>,
    /// Unit (SI), declared in the unit table.
    pub unit: Option<&'static str>,
    /// Display unit, declared under the unit.
    pub display_unit: Option<&'static str>,
}

impl Var {
    const fn base(name: &'static str, description: &'static str, ty: VarType) -> Var {
        Var {
            name,
            description,
            ty,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            start: Start::None,
            min: None,
            max: None,
            unit: None,
            display_unit: None,
        }
    }
    /// A Real variable (a local until made something else).
    pub const fn real(name: &'static str, description: &'static str) -> Var {
        Var::base(name, description, VarType::Real)
    }
    /// An Integer variable.
    pub const fn integer(name: &'static str, description: &'static str) -> Var {
        let mut v = Var::base(name, description, VarType::Integer);
        v.variability = Variability::Discrete;
        v
    }
    /// A Boolean variable.
    pub const fn boolean(name: &'static str, description: &'static str) -> Var {
        let mut v = Var::base(name, description, VarType::Boolean);
        v.variability = Variability::Discrete;
        v
    }
    /// A String variable.
    pub const fn string(name: &'static str, description: &'static str) -> Var {
        let mut v = Var::base(name, description, VarType::String);
        v.variability = Variability::Discrete;
        v
    }
    /// A fixed parameter with its start value.
    pub const fn param(mut self, start: f64) -> Var {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Exact);
        self.start = Start::Num(start);
        self
    }
    /// A fixed String parameter.
    pub const fn param_str(mut self, start: &'static str) -> Var {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Exact);
        self.start = Start::Str(start);
        self
    }
    /// Make a parameter tunable (settable between steps).
    pub const fn tunable(mut self) -> Var {
        self.variability = Variability::Tunable;
        self
    }
    /// An input with its start value.
    pub const fn input(mut self, start: f64) -> Var {
        self.causality = Causality::Input;
        self.initial = None;
        self.start = Start::Num(start);
        self
    }
    /// An output (initial calculated).
    pub const fn output(mut self) -> Var {
        self.causality = Causality::Output;
        self.initial = None;
        self
    }
    /// Mark a numeric variable as changing only at discrete instants.
    pub const fn discrete(mut self) -> Var {
        self.variability = Variability::Discrete;
        self
    }
    /// Inclusive range.
    pub const fn range(mut self, min: f64, max: f64) -> Var {
        self.min = Some(min);
        self.max = Some(max);
        self
    }
    /// Lower bound only.
    pub const fn min(mut self, min: f64) -> Var {
        self.min = Some(min);
        self
    }
    /// SI unit.
    pub const fn unit(mut self, unit: &'static str) -> Var {
        self.unit = Some(unit);
        self
    }
    /// SI unit and display unit.
    pub const fn units(mut self, unit: &'static str, display: &'static str) -> Var {
        self.unit = Some(unit);
        self.display_unit = Some(display);
        self
    }
    /// True for variables an importer may set before initialization.
    pub fn settable_before_init(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
            && self.variability != Variability::Constant
    }
    /// True for variables an importer may set between steps.
    pub fn settable_while_stepping(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
    }
    /// The allowed range as text, for error messages.
    pub fn range_text(&self) -> String {
        let lo = self.min.map_or("-inf".to_string(), |v| format!("{v}"));
        let hi = self.max.map_or("+inf".to_string(), |v| format!("{v}"));
        let unit = self.unit.map_or(String::new(), |u| format!(" {u}"));
        format!("[{lo}, {hi}]{unit}")
    }
    /// Check a numeric value against type, finiteness and range.
    pub fn check_value(&self, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!(
                "{} = {value} is not a finite number; allowed range {}",
                self.name,
                self.range_text()
            ));
        }
        if self.min.is_some_and(|m| value < m) || self.max.is_some_and(|m| value > m) {
            return Err(format!(
                "{} = {value} is outside the allowed range {}",
                self.name,
                self.range_text()
            ));
        }
        Ok(())
    }
}

/// A unit of the unit table: SI base-unit exponents and display units.
#[derive(Clone, Copy, Debug)]
pub struct Unit {
    /// Unit name as used by variables.
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub base: [i32; 8],
    /// Display units: (name, factor) with display = factor · SI value.
    pub display: &'static [(&'static str, f64)],
}

/// The shared unit table of this project's FMUs (SI, with the display units
/// naval architects use).
pub const STANDARD_UNITS: &[Unit] = &[
    Unit {
        name: "m",
        base: [0, 1, 0, 0, 0, 0, 0, 0],
        display: &[],
    },
    Unit {
        name: "m/s",
        base: [0, 1, -1, 0, 0, 0, 0, 0],
        display: &[("kt", 1.0 / 0.514_444_444_444_444_5)],
    },
    Unit {
        name: "m/s2",
        base: [0, 1, -2, 0, 0, 0, 0, 0],
        display: &[],
    },
    Unit {
        name: "s",
        base: [0, 0, 1, 0, 0, 0, 0, 0],
        display: &[],
    },
    Unit {
        name: "rad",
        base: [0, 0, 0, 0, 0, 0, 0, 1],
        display: &[("deg", 57.295_779_513_082_32)],
    },
    Unit {
        name: "rad/s",
        base: [0, 0, -1, 0, 0, 0, 0, 1],
        display: &[("deg/s", 57.295_779_513_082_32)],
    },
    Unit {
        name: "rad/s2",
        base: [0, 0, -2, 0, 0, 0, 0, 1],
        display: &[],
    },
    Unit {
        name: "N",
        base: [1, 1, -2, 0, 0, 0, 0, 0],
        display: &[("kN", 1e-3), ("t", 1.0 / 9806.65)],
    },
    Unit {
        name: "N.m",
        base: [1, 2, -2, 0, 0, 0, 0, 0],
        display: &[("kN.m", 1e-3), ("t.m", 1.0 / 9806.65)],
    },
    Unit {
        name: "N/m",
        base: [1, 0, -2, 0, 0, 0, 0, 0],
        display: &[("kN/m", 1e-3)],
    },
    Unit {
        name: "N.s/m",
        base: [1, 0, -1, 0, 0, 0, 0, 0],
        display: &[("kN.s/m", 1e-3)],
    },
    Unit {
        name: "N.m/rad",
        base: [1, 2, -2, 0, 0, 0, 0, -1],
        display: &[("kN.m/deg", 1e-3 / 57.295_779_513_082_32)],
    },
    Unit {
        name: "W",
        base: [1, 2, -3, 0, 0, 0, 0, 0],
        display: &[("kW", 1e-3)],
    },
    Unit {
        name: "kg",
        base: [1, 0, 0, 0, 0, 0, 0, 0],
        display: &[("t", 1e-3)],
    },
    Unit {
        name: "1",
        base: [0, 0, 0, 0, 0, 0, 0, 0],
        display: &[],
    },
];

/// Defines a variable table and an enum of its entries in one place, so the
/// value reference of each variable is its position in the table.
///
/// ```ignore
/// fmi2_export::variables! {
///     /// Variables of the oscillator.
///     pub enum V in VARS {
///         K = Var::real("k", "Spring constant").param(1.0).min(0.0),
///         X = Var::real("x", "Position").output(),
///     }
/// }
/// ```
#[macro_export]
macro_rules! variables {
    ($(#[$m:meta])* $vis:vis enum $name:ident in $table:ident { $($id:ident = $def:expr),* $(,)? }) => {
        $(#[$m])*
        #[allow(non_camel_case_types, clippy::upper_case_acronyms)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[repr(u32)]
        $vis enum $name { $($id),* }
        impl From<$name> for usize {
            fn from(v: $name) -> usize { v as usize }
        }
        /// The variable table; a variable's value reference is its index.
        $vis static $table: &[$crate::Var] = &[$($def),*];
    };
}

/// Current values of all variables, indexed by value reference. Real,
/// Integer and Boolean values are held as `f64` (exact for `i32` and bool).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values {
    /// Numeric values (String entries hold 0).
    pub num: Vec<f64>,
    /// String values (numeric entries hold the empty string).
    pub strings: Vec<String>,
}

impl Values {
    /// Start values of a table (calculated variables start at 0).
    pub fn from_table(vars: &[Var]) -> Values {
        let mut num = vec![0.0; vars.len()];
        let mut strings = vec![String::new(); vars.len()];
        for (i, v) in vars.iter().enumerate() {
            match v.start {
                Start::Num(x) => num[i] = x,
                Start::Str(s) => strings[i] = s.to_string(),
                Start::None => {}
            }
        }
        Values { num, strings }
    }
    /// A numeric value.
    #[inline]
    pub fn get(&self, i: impl Into<usize>) -> f64 {
        self.num[i.into()]
    }
    /// Set a numeric value.
    #[inline]
    pub fn set(&mut self, i: impl Into<usize>, x: f64) {
        self.num[i.into()] = x;
    }
    /// A Boolean value.
    #[inline]
    pub fn get_bool(&self, i: impl Into<usize>) -> bool {
        self.num[i.into()] != 0.0
    }
    /// An Integer value.
    #[inline]
    pub fn get_int(&self, i: impl Into<usize>) -> i32 {
        self.num[i.into()] as i32
    }
    /// A String value.
    pub fn get_str(&self, i: impl Into<usize>) -> &str {
        &self.strings[i.into()]
    }
}
