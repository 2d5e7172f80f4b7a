//! The committed modelDescription files are the record of released value references: a variable they
//! list keeps its name, type and value reference for good. New variables go at the end of a
//! declaration list, where they take new numbers.

use std::path::Path;

use ims_fmu::variables::Variable;
use quick_xml::events::Event;
use quick_xml::Reader;

/// One recorded variable: name, value reference, type element (`Real`, `Integer`, ...), causality and
/// `initial` (empty where the attribute is absent).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Recorded {
    pub name: String,
    pub vr: u32,
    pub ty: String,
    pub causality: String,
    pub initial: String,
}

/// The variables of a modelDescription.xml, in document order.
pub fn recorded(xml: &str) -> Result<Vec<Recorded>, String> {
    let mut reader = Reader::from_str(xml);
    let mut out = Vec::new();
    let mut open: Option<Recorded> = None;
    loop {
        match reader.read_event().map_err(|e| format!("modelDescription.xml: {e}"))? {
            Event::Start(e) | Event::Empty(e) => {
                let tag = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                if tag == "ScalarVariable" {
                    let (mut name, mut vr) = (None, None);
                    // FMI's default causality is local.
                    let (mut causality, mut initial) = ("local".to_string(), String::new());
                    for a in e.attributes() {
                        let a = a.map_err(|e| format!("modelDescription.xml: {e}"))?;
                        let value = a
                            .unescape_value()
                            .map_err(|e| format!("modelDescription.xml: {e}"))?
                            .into_owned();
                        match a.key.as_ref() {
                            b"name" => name = Some(value),
                            b"valueReference" => vr = value.parse::<u32>().ok(),
                            b"causality" => causality = value,
                            b"initial" => initial = value,
                            _ => {}
                        }
                    }
                    match (name, vr) {
                        (Some(name), Some(vr)) => {
                            open = Some(Recorded {
                                name,
                                vr,
                                ty: String::new(),
                                causality,
                                initial,
                            })
                        }
                        _ => return Err("a ScalarVariable without a name or a valid valueReference".into()),
                    }
                } else if let Some(mut var) = open.take() {
                    if matches!(tag.as_str(), "Real" | "Integer" | "Boolean" | "String" | "Enumeration") {
                        var.ty = tag;
                        out.push(var);
                    } else {
                        open = Some(var);
                    }
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    Ok(out)
}

/// What a table changes about the recorded variables: each message names the variable.
pub fn broken(record: &[Recorded], table: &[Variable]) -> Vec<String> {
    let mut out = Vec::new();
    for r in record {
        match table.iter().find(|v| v.name == r.name) {
            None => out.push(format!("'{}' (value reference {}) was removed", r.name, r.vr)),
            Some(v) if v.vr != r.vr => {
                out.push(format!("'{}' moved from value reference {} to {}", r.name, r.vr, v.vr))
            }
            Some(v) if v.var_type().name() != r.ty => out.push(format!(
                "'{}' changed its type from {} to {}",
                r.name,
                r.ty,
                v.var_type().name()
            )),
            Some(_) => {}
        }
    }
    out
}

/// The breaks of every FMU's table against its committed description (none when there is no file yet).
pub fn check(root: &Path) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    for f in crate::registry::FMUS {
        let path = root.join("modelDescription").join(format!("{}.xml", f.identifier));
        let Ok(xml) = std::fs::read_to_string(&path) else {
            continue;
        };
        for b in broken(&recorded(&xml)?, (f.variables)()) {
            out.push(format!("{}: {b}", f.identifier));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ims_fmu::variables::Variable;

    const XML: &str = r#"<fmiModelDescription><ModelVariables>
        <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
        <ScalarVariable name="n" valueReference="1" causality="output"><Integer/></ScalarVariable>
    </ModelVariables></fmiModelDescription>"#;

    #[test]
    fn reads_names_references_and_types() {
        let r = recorded(XML).unwrap();
        let short: Vec<_> = r
            .iter()
            .map(|v| {
                (
                    v.name.as_str(),
                    v.vr,
                    v.ty.as_str(),
                    v.causality.as_str(),
                    v.initial.as_str(),
                )
            })
            .collect();
        assert_eq!(
            short,
            [("u", 0, "Real", "input", ""), ("n", 1, "Integer", "output", "")]
        );
    }

    #[test]
    fn renumbering_removing_and_retyping_are_breaks_appending_is_not() {
        let r = recorded(XML).unwrap();
        let same = [
            Variable::real_input("u", 0, 0.0),
            Variable::integer_output("n", 1),
            Variable::real_input("new", 2, 0.0),
        ];
        assert!(broken(&r, &same).is_empty());
        let moved = [
            Variable::real_input("w", 0, 0.0),
            Variable::real_input("u", 1, 0.0),
            Variable::integer_output("n", 2),
        ];
        let b = broken(&r, &moved);
        assert!(
            b.iter().any(|m| m.contains("'u' moved from value reference 0 to 1")),
            "{b:?}"
        );
        assert!(
            b.iter().any(|m| m.contains("'n' moved from value reference 1 to 2")),
            "{b:?}"
        );
        let gone = [Variable::real_input("u", 0, 0.0)];
        assert_eq!(
            broken(&r, &gone),
            vec!["'n' (value reference 1) was removed".to_string()]
        );
        let retyped = [Variable::real_input("u", 0, 0.0), Variable::real_output("n", 1, true)];
        assert_eq!(
            broken(&r, &retyped),
            vec!["'n' changed its type from Integer to Real".to_string()]
        );
    }

    #[test]
    fn released_value_references_never_change() {
        let b = check(&crate::workspace_root()).unwrap();
        assert!(
            b.is_empty(),
            "released value references changed: {b:?}; declare new variables at the end of the list instead"
        );
        // The record is not empty: every FMU's committed description was read.
        for f in crate::registry::FMUS {
            let xml = std::fs::read_to_string(
                crate::workspace_root()
                    .join("modelDescription")
                    .join(format!("{}.xml", f.identifier)),
            )
            .unwrap();
            assert_eq!(recorded(&xml).unwrap().len(), (f.variables)().len(), "{}", f.identifier);
        }
    }
}
