//! ModelStructure of every committed modelDescription.xml, read back with an XML parser: indices are
//! 1-based positions in ModelVariables, Outputs lists every output in order, dependencies name the
//! declared inputs (and, in model exchange, where the continuous states are knowns too, every continuous
//! state for a continuous output), Derivatives lists the derivatives in the order of the state vector,
//! and InitialUnknowns lists exactly the outputs whose initial value is calculated.

use fmu_build::record::recorded;
use quick_xml::events::Event;
use quick_xml::Reader;

/// The Unknowns of ModelStructure: (index, dependencies) of Outputs, indices of InitialUnknowns.
#[derive(Default)]
struct Parsed {
    outputs: Vec<(usize, Option<Vec<usize>>)>,
    derivatives: Vec<(usize, Option<Vec<usize>>)>,
    initial_unknowns: Vec<usize>,
}

fn attr(e: &quick_xml::events::BytesStart, key: &[u8]) -> Option<String> {
    e.attributes()
        .flatten()
        .find(|a| a.key.as_ref() == key)
        .and_then(|a| a.unescape_value().ok())
        .map(|v| v.into_owned())
}

fn parse(xml: &str) -> Parsed {
    let mut reader = Reader::from_str(xml);
    let mut p = Parsed::default();
    let mut section = String::new();
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                b"Outputs" | b"InitialUnknowns" | b"Derivatives" => {
                    section = String::from_utf8_lossy(e.name().as_ref()).into_owned()
                }
                b"Unknown" => {
                    let index: usize = attr(&e, b"index").unwrap().parse().unwrap();
                    let deps = attr(&e, b"dependencies").map(|d| {
                        d.split_whitespace()
                            .map(|i| i.parse::<usize>().unwrap())
                            .collect::<Vec<_>>()
                    });
                    match section.as_str() {
                        "Outputs" => p.outputs.push((index, deps)),
                        "Derivatives" => p.derivatives.push((index, deps)),
                        "InitialUnknowns" => p.initial_unknowns.push(index),
                        other => panic!("an Unknown in {other}"),
                    }
                }
                _ => {}
            },
            Event::End(e) if matches!(e.name().as_ref(), b"Outputs" | b"Derivatives" | b"InitialUnknowns") => {
                section.clear()
            }
            Event::Eof => break,
            _ => {}
        }
    }
    p
}

#[test]
fn model_structure_indices_point_at_the_right_variables() {
    let root = fmu_build::workspace_root();
    for f in fmu_build::registry::FMUS {
        let xml = std::fs::read_to_string(root.join("modelDescription").join(format!("{}.xml", f.identifier))).unwrap();
        let p = parse(&xml);
        // The variables in document order, read by the record of released value references.
        let vars: Vec<(String, String, String)> = recorded(&xml)
            .unwrap()
            .into_iter()
            .map(|v| (v.name, v.causality, v.initial))
            .collect();
        let id = f.identifier;
        let table = (f.variables)();
        // Model exchange's continuous states (1-based indices), in the order of the derivatives.
        let states: Vec<(usize, usize)> = ims_fmu::variables::continuous_states(table)
            .into_iter()
            .map(|(x, d)| (x as usize + 1, d as usize + 1))
            .collect();
        assert_eq!(
            p.derivatives,
            states.iter().map(|&(_, d)| (d, None)).collect::<Vec<_>>(),
            "{id}: Derivatives lists the derivatives in the order of the state vector"
        );
        assert!(
            xml.contains("<ModelExchange "),
            "{id}: every FMU of the project offers model exchange"
        );
        let is_state = |i: usize| states.iter().any(|&(x, _)| x == i);
        let outputs: Vec<usize> = (1..=vars.len()).filter(|&i| vars[i - 1].1 == "output").collect();
        assert!(!outputs.is_empty(), "{id}");
        assert_eq!(
            p.outputs.iter().map(|o| o.0).collect::<Vec<_>>(),
            outputs,
            "{id}: Outputs lists every output, in order"
        );
        for (index, deps) in &p.outputs {
            let deps = deps
                .as_ref()
                .unwrap_or_else(|| panic!("{id}: output {index} states its dependencies"));
            let table = &table[index - 1];
            assert_eq!(
                table.name,
                vars[index - 1].0,
                "{id}: index {index} is the table's variable"
            );
            let (on_states, on_inputs): (Vec<usize>, Vec<usize>) = deps.iter().partition(|&&d| is_state(d));
            for d in &on_inputs {
                assert_eq!(
                    vars[d - 1].1,
                    "input",
                    "{id}: output '{}' depends on '{}'",
                    vars[index - 1].0,
                    vars[d - 1].0
                );
            }
            let expected: Vec<String> = match table.dependencies {
                ims_fmu::variables::Dependencies::None => vec![],
                ims_fmu::variables::Dependencies::On(names) => names.iter().map(|n| n.to_string()).collect(),
            };
            let named: Vec<String> = on_inputs.iter().map(|d| vars[d - 1].0.clone()).collect();
            assert_eq!(named, expected, "{id}: dependencies of '{}'", table.name);
            // The continuous states as knowns: all of them for a continuous output, none otherwise.
            let continuous = table.variability == ims_fmu::variables::Variability::Continuous;
            let all_states: Vec<usize> = if continuous {
                states.iter().map(|&(x, _)| x).collect()
            } else {
                vec![]
            };
            let mut on_states = on_states;
            on_states.sort_unstable();
            let mut all_states = all_states;
            all_states.sort_unstable();
            assert_eq!(on_states, all_states, "{id}: state dependencies of '{}'", table.name);
        }
        let calculated: Vec<usize> = outputs.iter().copied().filter(|&i| vars[i - 1].2 != "exact").collect();
        assert_eq!(p.initial_unknowns, calculated, "{id}: InitialUnknowns");
    }
}
