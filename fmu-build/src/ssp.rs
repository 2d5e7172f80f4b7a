//! The closed loop as an SSP 1.0 package (target/fmu/ImsClosedLoop.ssp): scenario, controller and plant
//! with their connections, a default experiment at 5 ms, and one parameter set per FMU (resources/*.ssv),
//! both written from one cylinder datasheet so that controller and plant see the same cylinder and valves.

use std::f64::consts::FRAC_PI_4;
use std::path::{Path, PathBuf};

use ims_control::bounds::MassAndLoad;
use ims_fmu::description::legal;
use ims_fmu::variables::Variable;
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::registry::{find, FmuSpec};

/// A cylinder-and-valves datasheet, in SI units; pressures absolute.
#[derive(Clone, Debug, PartialEq)]
pub struct Datasheet {
    /// Piston (bore) diameter [m].
    pub bore: f64,
    /// Rod diameter [m].
    pub rod: f64,
    /// Stroke [m].
    pub stroke: f64,
    /// Dead volume of the head side at x = 0 (hoses, valve block) [m3].
    pub v01: f64,
    /// Dead volume of the rod side at x = stroke [m3].
    pub v02: f64,
    /// Supply pressure, absolute [Pa].
    pub ps: f64,
    /// Tank pressure, absolute [Pa].
    pub pt: f64,
    /// Valve 1 (head side): rated flow [m3/s] at the rated pressure drop across one metering edge [Pa].
    pub q1_rated: f64,
    pub dp1_rated: f64,
    /// Valve 2 (rod side): rated flow [m3/s] at its rated pressure drop [Pa].
    pub q2_rated: f64,
    pub dp2_rated: f64,
    /// Nominal moving mass (plant) and the range the controller must cover [kg].
    pub mass: f64,
    pub mass_min: f64,
    pub mass_max: f64,
    /// Range of the external load in +x [N] (a load resisting extension is negative).
    pub load_min: f64,
    pub load_max: f64,
    /// Viscous friction [N.s/m].
    pub friction: f64,
}

/// One parameter value of an SSV file.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
}

/// A named value with the text written beside it in the SSV (unit and meaning).
pub type Parameter = (&'static str, Value, String);

impl Datasheet {
    /// The cylinder and valves the FMUs' defaults describe: bore 90 mm, rod 64.8 mm, stroke 600 mm,
    /// 0.5 l dead volumes, 200 bar supply and 3 bar tank (absolute), valves of 106.8 l/min at 10 bar
    /// (kv = 1.78e-6 m3/(s.Pa0.5)), 400 kg (250-600 kg), loads within +-62.5 kN, 2000 N.s/m.
    pub fn project_default() -> Self {
        Datasheet {
            bore: 0.09,
            rod: 0.0648,
            stroke: 0.6,
            v01: 5e-4,
            v02: 5e-4,
            ps: 20e6,
            pt: 0.3e6,
            q1_rated: 1.78e-3,
            dp1_rated: 1e6,
            q2_rated: 1.78e-3,
            dp2_rated: 1e6,
            mass: 400.0,
            mass_min: 250.0,
            mass_max: 600.0,
            load_min: -62.5e3,
            load_max: 62.5e3,
            friction: 2000.0,
        }
    }

    fn check(&self) -> Result<(), String> {
        let positive = [
            ("bore", self.bore),
            ("rod", self.rod),
            ("stroke", self.stroke),
            ("head-side dead volume", self.v01),
            ("rod-side dead volume", self.v02),
            ("supply pressure", self.ps),
            ("valve 1 rated flow", self.q1_rated),
            ("valve 1 rated pressure drop", self.dp1_rated),
            ("valve 2 rated flow", self.q2_rated),
            ("valve 2 rated pressure drop", self.dp2_rated),
            ("mass", self.mass),
            ("minimum mass", self.mass_min),
        ];
        for (what, x) in positive {
            if !(x.is_finite() && x > 0.0) {
                return Err(format!("{what} = {x}: must be a finite value > 0"));
            }
        }
        let rules = [
            (self.rod < self.bore, format!("rod {} m must be thinner than the bore {} m", self.rod, self.bore)),
            (self.pt.is_finite() && self.pt >= 0.0, format!("tank pressure {} Pa (absolute) must be >= 0", self.pt)),
            (self.ps > self.pt, format!("supply pressure {} Pa must exceed the tank pressure {} Pa", self.ps, self.pt)),
            (self.mass_max.is_finite() && self.mass_max >= self.mass_min, format!("maximum mass {} kg must be >= the minimum {} kg", self.mass_max, self.mass_min)),
            ((self.mass_min..=self.mass_max).contains(&self.mass), format!("mass {} kg must lie in [{}, {}] kg", self.mass, self.mass_min, self.mass_max)),
            (self.load_min.is_finite() && self.load_max.is_finite() && self.load_max >= self.load_min, format!("load range [{}, {}] N must be finite and ordered", self.load_min, self.load_max)),
            (self.friction.is_finite() && self.friction >= 0.0, format!("friction {} N.s/m must be >= 0", self.friction)),
        ];
        match rules.into_iter().find(|(ok, _)| !ok) {
            Some((_, e)) => Err(e),
            None => Ok(()),
        }
    }

    /// Parameters common to controller and plant: the cylinder's geometry, the pressures and the valves.
    fn shared(&self) -> Vec<Parameter> {
        let a1 = FRAC_PI_4 * self.bore * self.bore;
        let a2 = FRAC_PI_4 * (self.bore * self.bore - self.rod * self.rod);
        let kv1 = self.q1_rated / self.dp1_rated.sqrt();
        let kv2 = self.q2_rated / self.dp2_rated.sqrt();
        vec![
            ("A1", Value::Real(a1), format!("m2: head-side piston area, bore {} mm", self.bore * 1e3)),
            ("A2", Value::Real(a2), format!("m2: rod-side annulus area, rod {} mm", self.rod * 1e3)),
            ("V01", Value::Real(self.v01), "m3: head-side dead volume at x = 0".into()),
            ("V02", Value::Real(self.v02), "m3: rod-side dead volume at x = x_max".into()),
            ("x_max", Value::Real(self.stroke), "m: stroke".into()),
            ("Ps", Value::Real(self.ps), "Pa, absolute: supply pressure".into()),
            ("Pt", Value::Real(self.pt), "Pa, absolute: tank pressure".into()),
            (
                "kv1",
                Value::Real(kv1),
                format!("m3/(s.Pa0.5): valve 1, {} l/min at {} bar", self.q1_rated * 6e4, self.dp1_rated * 1e-5),
            ),
            (
                "kv2",
                Value::Real(kv2),
                format!("m3/(s.Pa0.5): valve 2, {} l/min at {} bar", self.q2_rated * 6e4, self.dp2_rated * 1e-5),
            ),
        ]
    }

    /// The plant's parameter set.
    pub fn plant(&self) -> Result<Vec<Parameter>, String> {
        self.check()?;
        let mut p = self.shared();
        p.push(("m", Value::Real(self.mass), "kg: moving mass".into()));
        p.push(("b", Value::Real(self.friction), "N.s/m: viscous friction".into()));
        Ok(p)
    }

    /// The controller's parameter set: the same cylinder and valves, and the adaptation bounds derived
    /// from the mass and load ranges (theta1 = 1/m, theta3 = F/m, theta2 = b/m; eq. (19)).
    pub fn controller(&self) -> Result<Vec<Parameter>, String> {
        self.check()?;
        let b = MassAndLoad { m_min: self.mass_min, m_max: self.mass_max, f_min: self.load_min, f_max: self.load_max }
            .theta_bounds()
            .map_err(|(name, value, rule)| format!("{name} = {value}: {rule}"))?;
        let theta2 = self.friction / self.mass;
        let theta2_max = f64::max(20.0, 2.0 * self.friction / self.mass_min);
        let mut p = self.shared();
        p.extend([
            ("theta_min_1", Value::Real(b.theta_min_1), format!("1/kg: 1/m_max, m_max = {} kg", self.mass_max)),
            ("theta_max_1", Value::Real(b.theta_max_1), format!("1/kg: 1/m_min, m_min = {} kg", self.mass_min)),
            ("theta_hat_0_1", Value::Real(1.0 / self.mass), format!("1/kg: 1/m, m = {} kg", self.mass)),
            ("theta_min_2", Value::Real(0.0), "1/s: b/m >= 0".into()),
            ("theta_max_2", Value::Real(theta2_max), "1/s: max(20, 2 b/m_min)".into()),
            ("theta_hat_0_2", Value::Real(theta2), format!("1/s: b/m, b = {} N.s/m", self.friction)),
            (
                "theta_min_3",
                Value::Real(b.theta_min_3),
                format!("m/s2: least F/m over loads [{}, {}] N and the mass range", self.load_min, self.load_max),
            ),
            ("theta_max_3", Value::Real(b.theta_max_3), "m/s2: greatest F/m over the same ranges".into()),
            ("theta_hat_0_3", Value::Real(0.0f64.clamp(b.theta_min_3, b.theta_max_3)), "m/s2: no load assumed at the start (within the bounds)".into()),
            ("m_min", Value::Real(self.mass_min), "kg: the mass range the bounds come from".into()),
            ("m_max", Value::Real(self.mass_max), "kg".into()),
            ("F_min", Value::Real(self.load_min), "N: the load range the bounds come from".into()),
            ("F_max", Value::Real(self.load_max), "N".into()),
        ]);
        Ok(p)
    }
}

fn num(x: f64) -> String {
    format!("{x}")
}

type Xml = Writer<Vec<u8>>;
type XmlResult = Result<(), std::io::Error>;

fn start(w: &mut Xml) -> XmlResult {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    Ok(())
}

fn finish(w: Xml) -> String {
    let mut s = String::from_utf8_lossy(&w.into_inner()).into_owned();
    s.push('\n');
    s
}

/// The parameters of `params` that the FMU has; the controller-only range parameters are skipped for the
/// plant, anything else unknown is an error (a table and this writer out of step).
fn for_fmu(spec: &FmuSpec, params: &[Parameter]) -> Result<Vec<Parameter>, String> {
    let vars = (spec.variables)();
    let mut out = Vec::new();
    for (name, value, text) in params {
        if vars.iter().any(|v| v.name == *name) {
            out.push((*name, value.clone(), text.clone()));
        } else if !matches!(*name, "m_min" | "m_max" | "F_min" | "F_max") {
            return Err(format!("{} has no parameter '{name}'", spec.identifier));
        }
    }
    Ok(out)
}

/// An SSV parameter set.
pub fn ssv(name: &str, params: &[Parameter]) -> Result<String, String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let tool = crate::generation_tool();
    let r: XmlResult = (|| {
        start(&mut w)?;
        w.create_element("ssv:ParameterSet")
            .with_attributes([
                ("xmlns:ssv", "http://ssp-standard.org/SSP1/SystemStructureParameterValues"),
                ("xmlns:ssc", "http://ssp-standard.org/SSP1/SystemStructureCommon"),
            ])
            .with_attributes(root_attributes(name, &tool))
            .write_inner_content(|w| {
                w.create_element("ssv:Parameters").write_inner_content(|w| {
                    for (pname, value, text) in params {
                        w.create_element("ssv:Parameter")
                            .with_attributes([("name", *pname), ("description", text.as_str())])
                            .write_inner_content(|w| {
                                match value {
                                    Value::Real(x) => w.create_element("ssv:Real").with_attribute(("value", num(*x).as_str())).write_empty()?,
                                    Value::Integer(n) => w.create_element("ssv:Integer").with_attribute(("value", n.to_string().as_str())).write_empty()?,
                                };
                                Ok::<(), std::io::Error>(())
                            })?;
                    }
                    Ok::<(), std::io::Error>(())
                })?;
                Ok::<(), std::io::Error>(())
            })?;
        Ok(())
    })();
    r.map_err(|e| format!("cannot write the parameter set {name}: {e}"))?;
    Ok(finish(w))
}

/// The version, name and legal metadata every SSP root element carries, after its namespaces.
fn root_attributes<'a>(name: &'a str, tool: &'a str) -> [(&'a str, &'a str); 6] {
    [
        ("version", "1.0"),
        ("name", name),
        ("author", legal::AUTHOR),
        ("copyright", legal::COPYRIGHT),
        ("license", legal::LICENSE_NAME),
        ("generationTool", tool),
    ]
}

/// The closed loop's connections: (from element, from connector, to element, to connector).
pub const CONNECTIONS: &[(&str, &str, &str, &str)] = &[
    ("ImsScenario", "x_d", "ImsController", "x_d"),
    ("ImsScenario", "F_ext", "ImsPlant", "F_ext"),
    ("ImsPlant", "x", "ImsController", "x"),
    ("ImsPlant", "x_dot", "ImsController", "x_dot"),
    ("ImsPlant", "P1", "ImsController", "P1"),
    ("ImsPlant", "P2", "ImsController", "P2"),
    ("ImsController", "u_v1", "ImsPlant", "u_v1"),
    ("ImsController", "u_v2", "ImsPlant", "u_v2"),
];

/// The communication step of the default experiment [s] (the controller's T_s).
pub const STEP: f64 = 0.005;

/// SystemStructure.ssd: elements with the connectors that are connected or parameterized, connections,
/// parameter bindings to resources/<id>.ssv, and the default experiment (libcosim reads the step from
/// its com.opensimulationplatform annotation).
pub fn ssd(elements: &[(&FmuSpec, Vec<Parameter>)], stop: f64) -> Result<String, String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let r: XmlResult = (|| {
        start(&mut w)?;
        let tool = crate::generation_tool();
        w.create_element("ssd:SystemStructureDescription")
            .with_attributes([
                ("xmlns:ssd", "http://ssp-standard.org/SSP1/SystemStructureDescription"),
                ("xmlns:ssc", "http://ssp-standard.org/SSP1/SystemStructureCommon"),
                ("xmlns:ssv", "http://ssp-standard.org/SSP1/SystemStructureParameterValues"),
                ("xmlns:osp", "http://opensimulationplatform.com/SSP/OSPAnnotations"),
            ])
            .with_attributes(root_attributes("ImsClosedLoop", &tool))
            .write_inner_content(|w| {
                w.create_element("ssd:System")
                    .with_attributes([
                        ("name", "ImsClosedLoop"),
                        ("description", "ImsScenario -> ImsController <-> ImsPlant: the closed loop of the paper's cases"),
                    ])
                    .write_inner_content(|w| {
                        w.create_element("ssd:Elements").write_inner_content(|w| {
                            for (spec, params) in elements {
                                component(w, spec, params)?;
                            }
                            Ok::<(), std::io::Error>(())
                        })?;
                        w.create_element("ssd:Connections").write_inner_content(|w| {
                            for (a, ca, b, cb) in CONNECTIONS {
                                w.create_element("ssd:Connection")
                                    .with_attributes([
                                        ("startElement", *a),
                                        ("startConnector", *ca),
                                        ("endElement", *b),
                                        ("endConnector", *cb),
                                    ])
                                    .write_empty()?;
                            }
                            Ok::<(), std::io::Error>(())
                        })?;
                        Ok::<(), std::io::Error>(())
                    })?;
                w.create_element("ssd:DefaultExperiment")
                    .with_attributes([("startTime", "0"), ("stopTime", num(stop).as_str())])
                    .write_inner_content(|w| {
                        w.create_element("ssd:Annotations").write_inner_content(|w| {
                            w.create_element("ssc:Annotation")
                                .with_attribute(("type", "com.opensimulationplatform"))
                                .write_inner_content(|w| {
                                    w.create_element("osp:Algorithm").write_inner_content(|w| {
                                        w.create_element("osp:FixedStepAlgorithm")
                                            .with_attribute(("baseStepSize", num(STEP).as_str()))
                                            .write_empty()?;
                                        Ok::<(), std::io::Error>(())
                                    })?;
                                    Ok::<(), std::io::Error>(())
                                })?;
                            Ok::<(), std::io::Error>(())
                        })?;
                        Ok::<(), std::io::Error>(())
                    })?;
                Ok::<(), std::io::Error>(())
            })?;
        Ok(())
    })();
    r.map_err(|e| format!("cannot write SystemStructure.ssd: {e}"))?;
    Ok(finish(w))
}

fn component(w: &mut Xml, spec: &FmuSpec, params: &[Parameter]) -> XmlResult {
    let id = spec.identifier;
    let source = format!("resources/{id}.fmu");
    let used: Vec<&Variable> = (spec.variables)()
        .iter()
        .filter(|v| {
            CONNECTIONS.iter().any(|(a, ca, b, cb)| (*a == id && *ca == v.name) || (*b == id && *cb == v.name))
                || params.iter().any(|(n, _, _)| *n == v.name)
        })
        .collect();
    w.create_element("ssd:Component")
        .with_attributes([("name", id), ("type", "application/x-fmu-sharedlibrary"), ("source", source.as_str())])
        .write_inner_content(|w| {
            w.create_element("ssd:Connectors").write_inner_content(|w| {
                for v in &used {
                    // The type only; units stay the FMU's (SSD units would need a Units section).
                    w.create_element("ssd:Connector")
                        .with_attributes([("name", v.name), ("kind", v.causality.name())])
                        .write_inner_content(|w| {
                            w.create_element(format!("ssc:{}", v.var_type().name())).write_empty()?;
                            Ok::<(), std::io::Error>(())
                        })?;
                }
                Ok::<(), std::io::Error>(())
            })?;
            if !params.is_empty() {
                let ssv = format!("resources/{id}.ssv");
                w.create_element("ssd:ParameterBindings").write_inner_content(|w| {
                    w.create_element("ssd:ParameterBinding")
                        .with_attributes([("type", "application/x-ssp-parameter-set"), ("source", ssv.as_str())])
                        .write_empty()?;
                    Ok::<(), std::io::Error>(())
                })?;
            }
            Ok::<(), std::io::Error>(())
        })?;
    Ok(())
}

/// The parameter sets of the three FMUs for `sheet` and scenario `case`: (spec, parameters) in the
/// order scenario, controller, plant.
pub fn parameter_sets(sheet: &Datasheet, case: i32) -> Result<Vec<(&'static FmuSpec, Vec<Parameter>)>, String> {
    let spec = |id: &str| find(id).ok_or_else(|| format!("no FMU {id} in the registry"));
    let scenario = vec![("case", Value::Integer(case), "which of the paper's cases".to_string())];
    Ok(vec![
        (spec("ImsScenario")?, scenario),
        (spec("ImsController")?, for_fmu(spec("ImsController")?, &sheet.controller()?)?),
        (spec("ImsPlant")?, for_fmu(spec("ImsPlant")?, &sheet.plant()?)?),
    ])
}

/// Writes the SSP package at `path` from the packaged FMUs in `fmu_dir`; returns its path.
pub fn write_ssp(path: &Path, fmu_dir: &Path, sheet: &Datasheet) -> Result<PathBuf, String> {
    let sets = parameter_sets(sheet, 1)?;
    let mut entries = vec![("SystemStructure.ssd".to_string(), ssd(&sets, 7.0)?.into_bytes())];
    for (spec, params) in &sets {
        let fmu = fmu_dir.join(format!("{}.fmu", spec.identifier));
        let bytes = std::fs::read(&fmu).map_err(|e| format!("{} is missing ({e}): package the FMUs first", fmu.display()))?;
        entries.push((format!("resources/{}.fmu", spec.identifier), bytes));
        entries.push((format!("resources/{}.ssv", spec.identifier), ssv(spec.identifier, params)?.into_bytes()));
    }
    crate::archive::write_zip(path, &entries)?;
    Ok(path.to_path_buf())
}

/// Writes `<dir>/ImsController.ssv` and `<dir>/ImsPlant.ssv` for `sheet`; returns their paths.
pub fn write_parameter_sets(dir: &Path, sheet: &Datasheet) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut out = Vec::new();
    for (spec, params) in parameter_sets(sheet, 1)?.iter().skip(1) {
        let path = dir.join(format!("{}.ssv", spec.identifier));
        std::fs::write(&path, ssv(spec.identifier, params)?).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        out.push(path);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ims_fmu::variables::Start;

    fn value(set: &[Parameter], name: &str) -> Option<Value> {
        set.iter().find(|(n, _, _)| *n == name).map(|(_, v, _)| v.clone())
    }

    #[test]
    fn controller_and_plant_get_the_same_cylinder_and_valves() {
        let sets = parameter_sets(&Datasheet::project_default(), 1).unwrap();
        let (ctrl, plant) = (&sets[1].1, &sets[2].1);
        for name in ["A1", "A2", "V01", "V02", "x_max", "Ps", "Pt"] {
            assert!(value(ctrl, name).is_some(), "{name}");
            assert_eq!(value(ctrl, name), value(plant, name), "{name}");
        }
        for name in ["kv1", "kv2"] {
            assert!(value(ctrl, name).is_some(), "{name}");
            assert_eq!(value(ctrl, name), value(plant, name), "{name}");
        }
    }

    #[test]
    fn the_default_datasheet_gives_the_fmus_defaults() {
        let sets = parameter_sets(&Datasheet::project_default(), 1).unwrap();
        for (spec, params) in &sets {
            for (name, v, _) in params {
                let var = (spec.variables)().iter().find(|x| x.name == *name).unwrap();
                match (v, var.start) {
                    (Value::Real(x), Start::Real(d)) => {
                        assert!((x - d).abs() <= 1e-15 * d.abs().max(1e-300), "{} {name}: {x} vs {d}", spec.identifier)
                    }
                    (Value::Integer(n), Start::Integer(d)) => assert_eq!(*n, d),
                    other => panic!("{name}: {other:?}"),
                }
            }
        }
    }

    #[test]
    fn a_63_36_mm_cylinder_at_160_bar() {
        let sheet = Datasheet {
            bore: 0.063,
            rod: 0.036,
            ps: 161e5,
            q1_rated: 60.0 / 6e4,
            dp1_rated: 35e5,
            mass: 150.0,
            mass_min: 100.0,
            mass_max: 300.0,
            load_min: -15e3,
            load_max: 5e3,
            ..Datasheet::project_default()
        };
        let ctrl = sheet.controller().unwrap();
        let a1 = match value(&ctrl, "A1") { Some(Value::Real(x)) => x, _ => panic!() };
        assert!((a1 - 3.1172e-3).abs() < 1e-7, "{a1}");
        assert_eq!(value(&ctrl, "theta_min_1"), Some(Value::Real(1.0 / 300.0)));
        assert_eq!(value(&ctrl, "theta_max_1"), Some(Value::Real(1.0 / 100.0)));
        assert_eq!(value(&ctrl, "theta_min_3"), Some(Value::Real(-150.0)));
        assert_eq!(value(&ctrl, "theta_max_3"), Some(Value::Real(50.0)));
        let kv1 = match value(&ctrl, "kv1") { Some(Value::Real(x)) => x, _ => panic!() };
        assert!((kv1 * (35e5f64).sqrt() - 1e-3).abs() < 1e-15);
    }

    #[test]
    fn nonsense_datasheets_are_refused_with_the_reason() {
        let e = Datasheet { rod: 0.1, ..Datasheet::project_default() }.plant().unwrap_err();
        assert!(e.contains("rod"), "{e}");
        let e = Datasheet { pt: 30e6, ..Datasheet::project_default() }.controller().unwrap_err();
        assert!(e.contains("supply pressure"), "{e}");
        let e = Datasheet { mass: 1000.0, ..Datasheet::project_default() }.controller().unwrap_err();
        assert!(e.contains("mass 1000"), "{e}");
        let e = Datasheet { q2_rated: f64::NAN, ..Datasheet::project_default() }.plant().unwrap_err();
        assert!(e.contains("valve 2 rated flow"), "{e}");
    }
}
