//! The units the project's FMUs use, with their SI base-unit exponents and display units.

/// One unit: name, exponents of (kg, m, s) and its display units (name, factor).
pub struct UnitDef {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    /// Whether the unit can be written with integer base exponents (m^3/(s*sqrt(Pa)) cannot).
    pub has_base: bool,
    pub display: &'static [(&'static str, f64)],
}

const fn u(name: &'static str, kg: i32, m: i32, s: i32) -> UnitDef {
    UnitDef {
        name,
        kg,
        m,
        s,
        has_base: true,
        display: &[],
    }
}

/// Every unit a variable table may name. A table naming another unit fails its tests.
pub const UNITS: &[UnitDef] = &[
    u("m", 0, 1, 0),
    u("m/s", 0, 1, -1),
    u("m/s2", 0, 1, -2),
    u("s", 0, 0, 1),
    u("1/s", 0, 0, -1),
    u("kg", 1, 0, 0),
    u("N", 1, 1, -2),
    u("N.s/m", 1, 0, -1),
    u("N/m", 1, 0, -2),
    UnitDef {
        name: "Pa",
        kg: 1,
        m: -1,
        s: -2,
        has_base: true,
        display: &[("bar", 1e-5), ("MPa", 1e-6)],
    },
    u("m2", 0, 2, 0),
    u("m3", 0, 3, 0),
    UnitDef {
        name: "m3/s",
        kg: 0,
        m: 3,
        s: -1,
        has_base: true,
        display: &[("l/min", 60000.0)],
    },
    UnitDef {
        name: "m3/(s.Pa0.5)",
        kg: 0,
        m: 0,
        s: 0,
        has_base: false,
        display: &[],
    },
    u("1/kg", -1, 0, 0),
    u("1/m2", 0, -2, 0),
    u("1/s2", 0, 0, -2),
    u("s2/(kg2.m2)", -2, -2, 2),
    u("Pa.s/m3", 1, -4, -1),
    u("Pa.m3/s", 1, 2, -3),
    u("m6/s2", 0, 6, -2),
    u("m3/(s.N)", -1, 2, 1),
    u("m3/(s.Pa)", -1, 4, 1),
    u("m/(s.N)", -1, 0, 1),
    u("1", 0, 0, 0),
    u("rad/s", 0, 0, -1),
    u("1/(Pa.m)", -1, 0, 2),
    u("Pa/s", 1, -1, -3),
    u("1/(m.s)", 0, -1, -1),
    u("1/(Pa.s)", -1, 1, 1),
];

pub fn find(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.name == name)
}
