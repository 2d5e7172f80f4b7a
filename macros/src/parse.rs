//! The grammar of `variables!`: one declaration per variable, in value-reference order.

use proc_macro2::Span;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{bracketed, Expr, Ident, LitInt, LitStr, Path, Token};

/// FMI 2.0 base types.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Ty {
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Causality {
    Input,
    Output,
    Parameter,
}

impl Causality {
    pub fn word(self) -> &'static str {
        match self {
            Causality::Input => "inputs",
            Causality::Output => "outputs",
            Causality::Parameter => "parameters",
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// A unit: one for every component, or one per component.
pub enum Unit {
    Same(LitStr),
    Each(Vec<LitStr>),
    /// A `let` list, one unit per component.
    List(Ident),
}

pub enum Depends {
    /// `dependencies=""`.
    Nothing,
    /// Every input of the FMU.
    AllInputs,
    Named(Vec<Ident>),
}

/// One declaration: a scalar, or a vector of `len` scalars named `name_1` ... `name_len`.
pub struct Var {
    pub doc: Vec<LitStr>,
    pub causality: Causality,
    pub name: Ident,
    /// Field path inside the view (defaults to the name).
    pub path: Vec<Ident>,
    pub ty: Ty,
    pub len: Option<usize>,
    pub len_span: Span,
    pub variability: Option<Variability>,
    pub start: Option<Expr>,
    pub unit: Option<Unit>,
    pub display: Option<LitStr>,
    pub min: Option<Expr>,
    pub max: Option<Expr>,
    pub depends: Depends,
    /// `derivative x`: this variable is the time derivative of state `x` (model exchange).
    pub derivative: Option<Ident>,
    /// `nominal e`: the nominal value for scaling.
    pub nominal: Option<Expr>,
}

/// `inputs: Type;` or `outputs: struct Name;` (a struct generated from the declarations).
pub struct View {
    pub causality: Causality,
    pub generate: bool,
    pub path: Path,
    pub doc: Vec<LitStr>,
}

/// `let NAME = ["...", ...];`: a list whose items `{NAME}` in a vector's description expands to.
pub struct List {
    pub name: Ident,
    pub items: Vec<LitStr>,
}

pub struct Input {
    pub views: Vec<View>,
    pub lists: Vec<List>,
    pub vars: Vec<Var>,
}

fn docs(input: ParseStream) -> syn::Result<Vec<LitStr>> {
    let mut doc = Vec::new();
    for attr in input.call(syn::Attribute::parse_outer)? {
        if !attr.path().is_ident("doc") {
            return Err(syn::Error::new_spanned(
                attr,
                "only doc comments may precede a declaration",
            ));
        }
        if let syn::Meta::NameValue(nv) = &attr.meta {
            if let Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s), ..
            }) = &nv.value
            {
                doc.push(s.clone());
            }
        }
    }
    Ok(doc)
}

fn causality(word: &str) -> Option<Causality> {
    match word {
        "input" => Some(Causality::Input),
        "output" => Some(Causality::Output),
        "parameter" => Some(Causality::Parameter),
        _ => None,
    }
}

/// `inputs`, `outputs`, `parameters`: the header of a view.
fn view_causality(word: &Ident) -> Option<Causality> {
    word.to_string().strip_suffix('s').and_then(causality)
}

fn strings(input: ParseStream) -> syn::Result<Vec<LitStr>> {
    let content;
    bracketed!(content in input);
    let items: Punctuated<LitStr, Token![,]> = content.parse_terminated(|p| p.parse(), Token![,])?;
    Ok(items.into_iter().collect())
}

impl Parse for Input {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut out = Input {
            views: Vec::new(),
            lists: Vec::new(),
            vars: Vec::new(),
        };
        while !input.is_empty() {
            let doc = docs(input)?;
            if input.peek(Token![let]) {
                input.parse::<Token![let]>()?;
                let name: Ident = input.parse()?;
                input.parse::<Token![=]>()?;
                let items = strings(input)?;
                input.parse::<Token![;]>()?;
                out.lists.push(List { name, items });
                continue;
            }
            let word: Ident = input.parse()?;
            if let Some(c) = view_causality(&word) {
                input.parse::<Token![:]>()?;
                let generate = input.peek(Token![struct]);
                if generate {
                    input.parse::<Token![struct]>()?;
                }
                let path: Path = input.parse()?;
                input.parse::<Token![;]>()?;
                out.views.push(View {
                    causality: c,
                    generate,
                    path,
                    doc,
                });
                continue;
            }
            let Some(causality) = causality(&word.to_string()) else {
                return Err(syn::Error::new(
                    word.span(),
                    "expected `input`, `output` or `parameter` (a variable), `inputs:`, `outputs:` or `parameters:` (a view), or `let` (a list)",
                ));
            };
            out.vars.push(Var::parse_rest(input, doc, causality)?);
        }
        Ok(out)
    }
}

impl Var {
    fn parse_rest(input: ParseStream, doc: Vec<LitStr>, causality: Causality) -> syn::Result<Var> {
        let name: Ident = input.parse()?;
        let mut path = vec![name.clone()];
        if input.peek(Token![=>]) {
            input.parse::<Token![=>]>()?;
            let p: Punctuated<Ident, Token![.]> = Punctuated::parse_separated_nonempty(input)?;
            path = p.into_iter().collect();
        }
        input.parse::<Token![:]>()?;
        let ty_word: Ident = input.parse()?;
        let ty = match ty_word.to_string().as_str() {
            "Real" => Ty::Real,
            "Integer" => Ty::Integer,
            "Boolean" => Ty::Boolean,
            "String" => Ty::String,
            _ => {
                return Err(syn::Error::new(
                    ty_word.span(),
                    "expected Real, Integer, Boolean or String",
                ))
            }
        };
        let (mut len, mut len_span) = (None, ty_word.span());
        if input.peek(syn::token::Bracket) {
            let content;
            bracketed!(content in input);
            let n: LitInt = content.parse()?;
            len_span = n.span();
            len = Some(n.base10_parse::<usize>()?);
        }
        let mut variability = None;
        if input.peek(Ident) {
            let w: Ident = input.fork().parse()?;
            let v = match w.to_string().as_str() {
                "fixed" => Some(Variability::Fixed),
                "tunable" => Some(Variability::Tunable),
                "discrete" => Some(Variability::Discrete),
                "continuous" => Some(Variability::Continuous),
                _ => None,
            };
            if v.is_some() {
                input.parse::<Ident>()?;
                variability = v;
            }
        }
        let mut start = None;
        if input.peek(Token![=]) {
            input.parse::<Token![=]>()?;
            start = Some(input.parse::<Expr>()?);
        }
        let mut var = Var {
            doc,
            causality,
            name,
            path,
            ty,
            len,
            len_span,
            variability,
            start,
            unit: None,
            display: None,
            min: None,
            max: None,
            depends: Depends::Nothing,
            derivative: None,
            nominal: None,
        };
        while input.peek(Token![,]) {
            input.parse::<Token![,]>()?;
            let key: Ident = input.parse()?;
            match key.to_string().as_str() {
                "unit" => {
                    var.unit = Some(if input.peek(syn::token::Bracket) {
                        Unit::Each(strings(input)?)
                    } else if input.peek(Ident) {
                        Unit::List(input.parse()?)
                    } else {
                        Unit::Same(input.parse()?)
                    })
                }
                "display" => var.display = Some(input.parse()?),
                "range" => match input.parse::<Expr>()? {
                    Expr::Range(r) if matches!(r.limits, syn::RangeLimits::Closed(_)) => {
                        var.min = r.start.map(|e| *e);
                        var.max = r.end.map(|e| *e);
                    }
                    other => return Err(syn::Error::new_spanned(other, "expected a closed range `lo..=hi`")),
                },
                "min" => var.min = Some(input.parse()?),
                "derivative" => var.derivative = Some(input.parse()?),
                "nominal" => var.nominal = Some(input.parse()?),
                "max" => var.max = Some(input.parse()?),
                "depends" => {
                    var.depends = if input.peek(syn::token::Bracket) {
                        let content;
                        bracketed!(content in input);
                        let names: Punctuated<Ident, Token![,]> = content.parse_terminated(Ident::parse, Token![,])?;
                        Depends::Named(names.into_iter().collect())
                    } else {
                        let w: Ident = input.parse()?;
                        if w != "inputs" {
                            return Err(syn::Error::new(
                                w.span(),
                                "expected `inputs` or a list `[a, b]` of inputs",
                            ));
                        }
                        Depends::AllInputs
                    }
                }
                _ => {
                    return Err(syn::Error::new(
                        key.span(),
                        "expected one of `unit`, `display`, `range`, `min`, `max`, `depends`, `derivative`, `nominal`",
                    ))
                }
            }
        }
        input.parse::<Token![;]>()?;
        Ok(var)
    }
}
