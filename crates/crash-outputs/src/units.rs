//! SI → case units, for every kind of output value.

use crate::quantities::Field;
use crash_core::units::{Dimension, LengthKind, UnitSystem};

/// Converts SI values to the case's unit system.
#[derive(Clone, Copy, Debug)]
pub struct Out(
    /// The case's unit system.
    pub UnitSystem,
);

impl Out {
    /// A value of `dim` in case units (lengths as vehicle lengths; angles in degrees).
    pub fn dim(self, v: f64, dim: Dimension) -> f64 {
        self.0.from_si(v, dim, LengthKind::Vehicle)
    }
    /// The case unit of `dim`, as the JSON writes it ("deg", "mph").
    pub fn symbol(self, dim: Dimension) -> &'static str {
        self.0.symbol(dim, LengthKind::Vehicle)
    }
    /// The case unit of `dim`, as the report writes it ("°", "mph").
    pub fn display(self, dim: Dimension) -> &'static str {
        match dim {
            Dimension::Angle => "°",
            Dimension::YawRate => "°/s",
            _ => self.symbol(dim),
        }
    }
    /// Ground distances (ft or m).
    pub fn distance(self, v: f64) -> f64 {
        self.0.from_si(v, Dimension::Length, LengthKind::Ground)
    }
    /// The unit of ground distances ("ft" or "m").
    pub fn distance_symbol(self) -> &'static str {
        self.0.symbol(Dimension::Length, LengthKind::Ground)
    }
    /// A value of a field (SI) in case units.
    pub fn field<G>(self, field: &Field<G>, si: Option<f64>) -> Option<f64> {
        si.map(|x| self.dim(x, field.dim))
    }
}
