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
//! in the view, `a.b` for nested structs; default: the name), the type (`Real`, `Real\[N\]`, `Integer`,
//! `Boolean`, `String`), optionally the variability (`fixed`, `tunable`, `discrete`, `continuous`), the
//! start value, then `unit`, `display`, `range lo..=hi`, `min`, `max`, `depends` (`inputs`, or a
//! list), `derivative x` (model exchange: this variable is the time derivative of the continuous state
//! `x`) and `nominal e` (the nominal value for scaling). Doc comments are the description.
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

#[cfg(test)]
mod tests {
    use quote::quote;

    /// The compile error `variables!` gives for `tokens`, if any.
    fn error(tokens: proc_macro2::TokenStream) -> Option<String> {
        let parsed: crate::parse::Input = match syn::parse2(tokens) {
            Ok(p) => p,
            Err(e) => return Some(e.to_string()),
        };
        crate::expand::expand(parsed).err().map(|e| e.to_string())
    }

    fn assert_error(tokens: proc_macro2::TokenStream, part: &str) {
        match error(tokens) {
            Some(e) => assert!(e.contains(part), "error {e:?} does not contain {part:?}"),
            None => panic!("expected an error containing {part:?}"),
        }
    }

    #[test]
    fn a_valid_declaration_expands() {
        let ok = quote! {
            inputs: struct I; outputs: struct O;
            input u: Real = 0.0; output y: Real, depends [u];
        };
        assert_eq!(error(ok), None);
    }

    #[test]
    fn mistakes_are_compile_errors_that_say_what_is_wrong() {
        assert_error(
            quote! { parameters: struct P; parameter a: Real = 1.0; parameter a: Real = 2.0; },
            "declared twice",
        );
        assert_error(
            quote! { parameters: struct P; parameter w: Real[2] = 1.0; parameter w_1: Real = 2.0; },
            "declared twice",
        );
        assert_error(
            quote! { parameters: struct P; parameter a: Real = 1.0; parameter A: Real = 2.0; },
            "only in case",
        );
        assert_error(
            quote! { parameters: struct P; parameter w: Real[3] = [1.0, 2.0]; },
            "2 start values for 3 components",
        );
        assert_error(
            quote! { parameters: struct P; parameter w: Real[2] = 0.0, unit ["m"]; },
            "1 units for 2 components",
        );
        assert_error(
            quote! { parameters: struct P; parameter w: Real[2] = 0.0, unit U; },
            "no `let U` list",
        );
        assert_error(
            quote! { parameters: struct P; #[doc = "of {L}"] parameter w: Real[2] = 0.0; },
            "neither `{i}` nor a `let` list",
        );
        assert_error(
            quote! { parameters: struct P; let L = ["a"]; #[doc = "of {L}"] parameter w: Real[2] = 0.0; },
            "list `L` has 1 items",
        );
        assert_error(
            quote! { parameters: struct P; parameter n: Integer[2] = 0; },
            "only Real variables can be vectors",
        );
        assert_error(
            quote! { parameters: struct P; parameter a: Real; },
            "need a start value",
        );
        assert_error(
            quote! { parameters: struct P; parameter a: Real discrete = 1.0; },
            "not allowed for parameters",
        );
        assert_error(
            quote! { outputs: struct O; output n: Integer continuous; },
            "only Real variables can be continuous",
        );
        assert_error(
            quote! { outputs: struct O; inputs: struct I; input u: Real = 0.0; output y: Real, depends [v]; },
            "`v` is not an input",
        );
        assert_error(
            quote! { parameters: struct P; parameter a: Real = 1.0, depends inputs; },
            "only outputs carry dependencies",
        );
        assert_error(quote! { parameter a: Real = 1.0; }, "no view");
        assert_error(
            quote! { parameters: struct P; parameters: struct Q; parameter a: Real = 1.0; },
            "a second view",
        );
        assert_error(
            quote! { parameters: struct P; parameter a => b.c: Real = 1.0; },
            "no `a.b` paths",
        );
        assert_error(
            quote! { parameters: struct P; parameter a: Real = 1.0, display "bar"; },
            "a display unit needs a unit",
        );
        assert_error(
            quote! { parameters: struct P; parameter a: Real = 1.0, range 0.0..1.0; },
            "closed range",
        );
        assert_error(
            quote! { parameters: struct P; parameter a: Float = 1.0; },
            "expected Real, Integer, Boolean or String",
        );
        assert_error(
            quote! { variable a: Real = 1.0; },
            "expected `input`, `output` or `parameter`",
        );
        assert_error(
            quote! { parameters: struct P; parameter a: Real = 1.0, colour "red"; },
            "expected one of `unit`",
        );
    }
}
