//! `variables!`: each FMU variable declared once.
//!
//! A function-like procedural macro rather than `macro_rules!`: the table needs what a declarative
//! macro cannot do, or only through deep recursion: counting value references across vectors, spelling
//! a vector's scalar names (`theta_min_1` ...), filling descriptions per component, and checking
//! names and dependencies with errors that point at the declaration. A derive was the other choice,
//! but a struct cannot interleave inputs, outputs and parameters in the order of the table, and the
//! physics crates' own parameter structs (which must stay free of FMI) could not carry the attributes.
//!
//! ```text
//! variables! {
//!     inputs: ims_control::Measurements;      // an existing type (with Default) the inputs go into
//!     outputs: struct Outputs;                // or a struct generated from the declarations
//!     parameters: Parameters;
//!     let THETA = ["theta1 = 1/m", ...];      // items for `{THETA}` in a vector's description
//!
//!     /// Measured head-side pressure, absolute
//!     input P1 => p1: Real = 2e6, unit "Pa", display "bar";
//!     /// Valve 1 spool command; eq. (36)
//!     output u_v1 => control.u_v1: Real discrete, unit "1", depends inputs;
//!     /// Sampling time; eq. (7)
//!     parameter T_s => control.T_s: Real = 0.005, unit "s", range 1e-4..=0.1;
//!     /// Lower bound of {THETA}; eq. (19)
//!     parameter theta_min => control.theta_min: Real[6] = [...], unit ["1/kg", ...], range -1e12..=1e12;
//!     parameter mode => control.mode: Integer = 1, range 1..=4;
//! }
//! ```
//!
//! Each declaration is `input`, `output` or `parameter`, the FMI name, optionally `=> path` (the field
//! in the view, `a.b` for nested structs; default: the name), the type (`Real`, `Real[N]`, `Integer`,
//! `Boolean`, `String`), optionally the variability (`fixed`, `tunable`, `discrete`, `continuous`), the
//! start value, then `unit`, `display`, `range lo..=hi`, `min`, `max` and `depends` (`inputs`, or a
//! list). Doc comments are the description.
//!
//! It generates, in the invoking module: `mod vr` with one `u32` constant per declaration (value
//! references in declaration order, unique across types), `static VARIABLES` (the table the FMI layer,
//! modelDescription.xml and the documentation are made from), and per view `read_inputs` /
//! `write_inputs` (`outputs`, `parameters` alike), which move all of a view's variables in one call.
//! Integer fields convert with `TryFrom<i32>` (enums of the physics crates implement it), vectors with
//! `From<[f64; N]>` (arrays and nalgebra vectors).

mod expand;
mod parse;

use proc_macro::TokenStream;

/// Declares the variables of an FMU; see the crate documentation.
#[proc_macro]
pub fn variables(input: TokenStream) -> TokenStream {
    let parsed = syn::parse_macro_input!(input as parse::Input);
    match expand::expand(parsed) {
        Ok(tokens) => tokens.into(),
        Err(e) => e.to_compile_error().into(),
    }
}
