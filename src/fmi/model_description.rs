//! `modelDescription.xml` (FMI 2.0 or FMI 3.0 co-simulation, after the version of the
//! [`VariableTable`]) generated from the table, the GUID (FMI 3: instantiation token) that ties
//! an FMU binary to it, and FMI 3's `terminalsAndIcons.xml`.
//!
//! The GUID is a 128-bit FNV-1a hash of the canonical layout JSON and of the generated
//! description with the GUID left out, so it changes whenever the layout or the interface
//! (variables, types, units, start values, capabilities) changes, and is the same on every
//! machine and toolchain (no `std` hasher, no timestamps).

use super::variables::{
    Binding, Causality, EnumType, Start, ThrusterQuantity, VarType, Variable, VariableTable, UNITS,
};
use super::{ExportOptions, FmiVersion, MODEL_IDENTIFIER};
use crate::config::WRENCH_AXES;
use crate::config::{ConfigError, Layout};
use crate::geometry::Geometry;
use crate::settings::TmfSettings;
use std::fmt::Write;

/// Placeholder that stands for the GUID while the text to be hashed is generated.
const GUID_PLACEHOLDER: &str = "{GUID}";

/// Log categories the FMU understands (SetDebugLogging), with their descriptions (`{fmi}`
/// stands for the function prefix, `fmi2` or `fmi3`).
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    (
        "logEvents",
        "Control ticks and other events of the simulation",
    ),
    (
        "logStatusWarning",
        "Messages of calls that return {fmi}Warning",
    ),
    ("logStatusError", "Messages of calls that return {fmi}Error"),
    ("logAll", "All messages"),
];

/// The generated description and its GUID.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    pub guid: String,
    pub xml: String,
}

/// Validates `layout` and generates the model description of its FMI 2 FMU.
pub fn for_layout(layout: &Layout) -> Result<ModelDescription, ConfigError> {
    for_export(layout, FmiVersion::Fmi2, ExportOptions::default())
}

/// Validates `layout` and generates the model description of its FMU of `version`.
pub fn for_export(
    layout: &Layout,
    version: FmiVersion,
    options: ExportOptions,
) -> Result<ModelDescription, ConfigError> {
    let geometry = Geometry::from_layout(layout)?;
    let table = VariableTable::build(&geometry.thruster_names, version, options);
    Ok(generate(layout, &table))
}

/// Generates the model description of the FMU for `layout` with the variable table `table`.
pub fn generate(layout: &Layout, table: &VariableTable) -> ModelDescription {
    let template = match table.version() {
        FmiVersion::Fmi2 => render(layout, table),
        FmiVersion::Fmi3 => render_fmi3(layout, table),
    };
    let guid = guid_of(&layout.to_json_pretty(), &template);
    let xml = template.replacen(GUID_PLACEHOLDER, &guid, 1);
    ModelDescription { guid, xml }
}

/// `{8-4-4-4-12}` hex GUID of the layout JSON and the interface text.
fn guid_of(layout_json: &str, interface: &str) -> String {
    let mut hash = Fnv1a128::new();
    hash.write(layout_json.as_bytes());
    hash.write(&[0]);
    hash.write(interface.as_bytes());
    let h = hash.finish();
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        (h >> 96) as u32,
        (h >> 80) as u16,
        (h >> 64) as u16,
        (h >> 48) as u16,
        (h & 0xffff_ffff_ffff) as u64
    )
}

/// 128-bit FNV-1a (stable across platforms and Rust versions, unlike `DefaultHasher`).
struct Fnv1a128(u128);

impl Fnv1a128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013b;

    fn new() -> Self {
        Fnv1a128(Self::OFFSET)
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u128::from(b);
            self.0 = self.0.wrapping_mul(Self::PRIME);
        }
    }

    fn finish(&self) -> u128 {
        self.0
    }
}

fn render(layout: &Layout, table: &VariableTable) -> String {
    let mut x = String::with_capacity(64 * 1024);
    let description = format!(
        "Thruster Management Function for layout '{}' ({} thrusters): wrench allocation and pulse modulation",
        layout.name,
        layout.len()
    );
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{MODEL_IDENTIFIER}_{}" guid="{GUID_PLACEHOLDER}" description="{}" generationTool="tmf {}" version="{}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        escape(&layout.name),
        escape(&description),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );
    render_units(&mut x);
    render_type_definitions(&mut x, table, FmiVersion::Fmi2);
    render_log_categories(&mut x, FmiVersion::Fmi2);
    let step = 1.0 / TmfSettings::default().f_pwm;
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stepSize="{}"/>"#,
        number(step)
    );
    let _ = writeln!(x, "  <ModelVariables>");
    for v in table.variables() {
        render_variable(&mut x, v);
    }
    let _ = writeln!(x, "  </ModelVariables>");
    render_model_structure(&mut x, table);
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

fn render_units(x: &mut String) {
    let _ = writeln!(x, "  <UnitDefinitions>");
    for (name, kg, m, s, factor) in UNITS {
        let mut base = String::new();
        for (attribute, exponent) in [("kg", kg), ("m", m), ("s", s)] {
            if exponent != 0 {
                let _ = write!(base, r#" {attribute}="{exponent}""#);
            }
        }
        if factor != 1.0 {
            let _ = write!(base, r#" factor="{}""#, number(factor));
        }
        let _ = writeln!(x, r#"    <Unit name="{name}"><BaseUnit{base}/></Unit>"#);
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
}

/// The enumeration types, if the table declares enumerations (`--enumerations integer` makes
/// them Integer parameters instead).
fn render_type_definitions(x: &mut String, table: &VariableTable, version: FmiVersion) {
    let used = |e: EnumType| {
        table
            .variables()
            .iter()
            .any(|v| v.var_type == VarType::Enumeration(e))
    };
    let enumerations: Vec<EnumType> = EnumType::ALL.into_iter().filter(|e| used(*e)).collect();
    if enumerations.is_empty() {
        return;
    }
    let _ = writeln!(x, "  <TypeDefinitions>");
    for enumeration in enumerations {
        let (open, close) = match version {
            FmiVersion::Fmi2 => {
                let _ = writeln!(x, r#"    <SimpleType name="{}">"#, enumeration.type_name());
                (
                    "      <Enumeration>",
                    "      </Enumeration>\n    </SimpleType>",
                )
            }
            FmiVersion::Fmi3 => {
                let _ = writeln!(
                    x,
                    r#"    <EnumerationType name="{}">"#,
                    enumeration.type_name()
                );
                ("", "    </EnumerationType>")
            }
        };
        if !open.is_empty() {
            let _ = writeln!(x, "{open}");
        }
        let indent = if open.is_empty() {
            "      "
        } else {
            "        "
        };
        for (k, (name, description)) in enumeration.items().iter().enumerate() {
            let _ = writeln!(
                x,
                r#"{indent}<Item name="{name}" value="{}" description="{}"/>"#,
                k + 1,
                escape(description)
            );
        }
        let _ = writeln!(x, "{close}");
    }
    let _ = writeln!(x, "  </TypeDefinitions>");
}

fn render_log_categories(x: &mut String, version: FmiVersion) {
    let _ = writeln!(x, "  <LogCategories>");
    for (name, description) in LOG_CATEGORIES {
        let description = description.replace("{fmi}", version.prefix());
        let _ = writeln!(
            x,
            r#"    <Category name="{name}" description="{description}"/>"#
        );
    }
    let _ = writeln!(x, "  </LogCategories>");
}

fn render_variable(x: &mut String, v: &Variable) {
    let index = v.value_reference + 1;
    let _ = write!(
        x,
        r#"    <!-- {index} --><ScalarVariable name="{}" valueReference="{}" description="{}" causality="{}" variability="{}""#,
        escape(&v.name),
        v.value_reference,
        escape(&v.description),
        v.causality.name(),
        v.variability.name()
    );
    if let Some(initial) = v.initial {
        let _ = write!(x, r#" initial="{}""#, initial.name());
    }
    let _ = write!(x, ">");
    let mut attributes = String::new();
    if let VarType::Enumeration(enumeration) = v.var_type {
        let _ = write!(attributes, r#" declaredType="{}""#, enumeration.type_name());
    }
    if let Some(unit) = v.unit {
        let _ = write!(attributes, r#" unit="{unit}""#);
    }
    if let Some((min, max)) = v.range {
        let _ = write!(attributes, r#" min="{min}" max="{max}""#);
    }
    match v.start {
        Some(Start::Real(value)) => {
            let _ = write!(attributes, r#" start="{}""#, number(value));
        }
        Some(Start::Integer(value)) => {
            let _ = write!(attributes, r#" start="{value}""#);
        }
        Some(Start::Boolean(value)) => {
            let _ = write!(attributes, r#" start="{value}""#);
        }
        None => {}
    }
    let _ = writeln!(
        x,
        "<{}{attributes}/></ScalarVariable>",
        v.var_type.element(FmiVersion::Fmi2)
    );
}

/// Outputs do not depend directly on inputs at the same instant (a step samples the inputs
/// held from its start), hence the empty dependency lists: no algebraic loop through the TMF.
fn render_model_structure(x: &mut String, table: &VariableTable) {
    let outputs: Vec<u32> = table
        .variables()
        .iter()
        .filter(|v| v.causality == super::variables::Causality::Output)
        .map(|v| v.value_reference + 1)
        .collect();
    let _ = writeln!(x, "  <ModelStructure>");
    for section in ["Outputs", "InitialUnknowns"] {
        let _ = writeln!(x, "    <{section}>");
        for index in &outputs {
            let _ = writeln!(x, r#"      <Unknown index="{index}" dependencies=""/>"#);
        }
        let _ = writeln!(x, "    </{section}>");
    }
    let _ = writeln!(x, "  </ModelStructure>");
}

fn render_fmi3(layout: &Layout, table: &VariableTable) -> String {
    let mut x = String::with_capacity(32 * 1024);
    let description = format!(
        "Thruster Management Function for layout '{}' ({} thrusters): wrench allocation and pulse modulation",
        layout.name,
        layout.len()
    );
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{MODEL_IDENTIFIER}_{}" instantiationToken="{GUID_PLACEHOLDER}" description="{}" generationTool="tmf {}" version="{}" variableNamingConvention="structured">"#,
        escape(&layout.name),
        escape(&description),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="true" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="true" providesEvaluateDiscreteStates="false" canHandleVariableCommunicationStepSize="true"/>"#
    );
    render_units(&mut x);
    render_type_definitions(&mut x, table, FmiVersion::Fmi3);
    render_log_categories(&mut x, FmiVersion::Fmi3);
    let step = 1.0 / TmfSettings::default().f_pwm;
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stepSize="{}"/>"#,
        number(step)
    );
    let _ = writeln!(x, "  <ModelVariables>");
    let dimension_vr = table.n_thrusters_vr();
    for v in table.variables() {
        render_fmi3_variable(&mut x, v, dimension_vr);
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    let outputs = table
        .variables()
        .iter()
        .filter(|v| v.causality == Causality::Output);
    for v in outputs.clone() {
        let _ = writeln!(
            x,
            r#"    <Output valueReference="{}" dependencies=""/>"#,
            v.value_reference
        );
    }
    for v in outputs {
        let _ = writeln!(
            x,
            r#"    <InitialUnknown valueReference="{}" dependencies=""/>"#,
            v.value_reference
        );
    }
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

fn render_fmi3_variable(x: &mut String, v: &Variable, dimension_vr: Option<u32>) {
    let element = v.var_type.element(FmiVersion::Fmi3);
    let _ = write!(
        x,
        r#"    <{element} name="{}" valueReference="{}" description="{}" causality="{}" variability="{}""#,
        escape(&v.name),
        v.value_reference,
        escape(&v.description),
        v.causality.name(),
        v.variability.name()
    );
    if let Some(initial) = v.initial {
        let _ = write!(x, r#" initial="{}""#, initial.name());
    }
    if let VarType::Enumeration(enumeration) = v.var_type {
        let _ = write!(x, r#" declaredType="{}""#, enumeration.type_name());
    }
    if let Some(unit) = v.unit {
        let _ = write!(x, r#" unit="{unit}""#);
    }
    if let Some((min, max)) = v.range {
        let _ = write!(x, r#" min="{min}" max="{max}""#);
    }
    if let Some(start) = v.start {
        let one = match start {
            Start::Real(value) => number(value),
            Start::Integer(value) => value.to_string(),
            Start::Boolean(value) => value.to_string(),
        };
        let all = vec![one; v.len()].join(" ");
        let _ = write!(x, r#" start="{all}""#);
    }
    match (v.dimension, dimension_vr) {
        (Some(_), Some(vr)) => {
            let _ = writeln!(x, ">");
            let _ = writeln!(x, r#"      <Dimension valueReference="{vr}"/>"#);
            let _ = writeln!(x, "    </{element}>");
        }
        _ => {
            let _ = writeln!(x, "/>");
        }
    }
}

/// FMI 3 `terminalsAndIcons/terminalsAndIcons.xml`: a wrench-command terminal (the inputs
/// `Fx..Tz`) and a thrusters terminal (the per-thruster arrays).
pub fn terminals_and_icons(table: &VariableTable) -> String {
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(x, r#"<fmiTerminalsAndIcons fmiVersion="3.0">"#);
    let _ = writeln!(x, "  <Terminals>");
    let _ = writeln!(
        x,
        r#"    <Terminal name="wrenchCommand" matchingRule="bus" terminalKind="tmf.WrenchCommand" description="Commanded body-frame wrench: force Fx, Fy, Fz [N] and torque Tx, Ty, Tz [N.m]">"#
    );
    for v in table.variables() {
        if let Binding::Command(axis) = v.binding {
            let _ = writeln!(
                x,
                r#"      <TerminalMemberVariable variableName="{}" memberName="{}" variableKind="signal"/>"#,
                escape(&v.name),
                WRENCH_AXES[axis]
            );
        }
    }
    let _ = writeln!(x, "    </Terminal>");
    let _ = writeln!(
        x,
        r#"    <Terminal name="thrusters" matchingRule="bus" terminalKind="tmf.Thrusters" description="Per-thruster signals, arrays of dimension n_thrusters in layout order">"#
    );
    for quantity in ThrusterQuantity::ALL {
        if let Some(v) = table.by_name(quantity.name()) {
            let _ = writeln!(
                x,
                r#"      <TerminalMemberVariable variableName="{}" memberName="{}" variableKind="signal"/>"#,
                escape(&v.name),
                quantity.name()
            );
        }
    }
    let _ = writeln!(x, "    </Terminal>");
    let _ = writeln!(x, "  </Terminals>");
    let _ = writeln!(x, "</fmiTerminalsAndIcons>");
    x
}

/// Shortest text that reads back as the same double (`Display` of f64 round-trips).
fn number(value: f64) -> String {
    format!("{value}")
}

/// Escapes text for an XML attribute.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn description_of(layout: &Layout) -> ModelDescription {
        let names: Vec<String> = layout.thrusters.iter().map(|t| t.name.clone()).collect();
        generate(layout, &VariableTable::new(&names))
    }

    #[test]
    fn fnv1a_128_matches_the_published_test_vectors() {
        // Reference values of the FNV specification (draft-eastlake-fnv): "" and "a".
        assert_eq!(Fnv1a128::new().finish(), 0x6c62272e07bb014262b821756295c58d);
        let mut h = Fnv1a128::new();
        h.write(b"a");
        assert_eq!(h.finish(), 0xd228cb696f1a8caf78912b704e4a8964);
    }

    #[test]
    fn guid_changes_with_the_layout_and_with_the_interface() {
        let ref24 = Layout::builtin("ref24").unwrap();
        let base = description_of(&ref24);
        assert_eq!(base, description_of(&ref24), "generation is deterministic");

        let mut moved = ref24.clone();
        moved.thrusters[0].position = Some([0.5, 0.5, 0.25]);
        assert_ne!(description_of(&moved).guid, base.guid);

        let names: Vec<String> = ref24.thrusters.iter().map(|t| t.name.clone()).collect();
        let mut table = VariableTable::new(&names);
        assert_eq!(generate(&ref24, &table).guid, base.guid);
        table.variables_mut()[0].unit = Some("N.m");
        assert_ne!(generate(&ref24, &table).guid, base.guid);
    }

    #[test]
    fn description_has_one_block_per_thruster_and_lists_every_output() {
        let line2 = Layout::builtin("line2").unwrap();
        let md = description_of(&line2);
        assert!(md.xml.contains(r#"name="thruster[2].impulse""#));
        assert!(!md.xml.contains("thruster[3]"));
        assert!(md.xml.contains(&format!(r#"guid="{}""#, md.guid)));
        let outputs = md.xml.matches(r#"causality="output""#).count();
        let unknowns = md.xml.matches("<Unknown ").count();
        assert_eq!(
            unknowns,
            2 * outputs,
            "Outputs and InitialUnknowns list every output"
        );
        assert!(md.xml.contains(r#"stepSize="0.003""#), "1 / f_pwm = 3 ms");
    }

    #[test]
    fn fmi3_description_declares_arrays_sized_by_n_thrusters() {
        let line2 = Layout::builtin("line2").unwrap();
        let md = for_export(&line2, FmiVersion::Fmi3, ExportOptions::default()).unwrap();
        let fmi2 = for_layout(&line2).unwrap();
        assert_ne!(md.guid, fmi2.guid, "another interface, another token");
        assert!(md.xml.contains(r#"fmiVersion="3.0""#));
        assert!(md
            .xml
            .contains(&format!(r#"instantiationToken="{}""#, md.guid)));
        assert!(md.xml.contains(r#"<UInt64 name="n_thrusters""#));
        assert!(md.xml.contains(r#"<Boolean name="available""#));
        assert!(
            md.xml.contains(r#"start="true true""#),
            "one start value per element"
        );
        assert_eq!(md.xml.matches("<Dimension ").count(), 5);
        assert!(md.xml.contains(r#"<EnumerationType name="Allocator">"#));
        assert!(md.xml.contains(r#"<Float64 name="Fx""#));
        assert!(md.xml.contains("fmi3Warning") && !md.xml.contains("fmi2"));
        assert_eq!(
            md.xml.matches("<Output ").count(),
            md.xml.matches(r#"causality="output""#).count()
        );
        let terminals = terminals_and_icons(&VariableTable::build(
            &["a".into(), "b".into()],
            FmiVersion::Fmi3,
            ExportOptions::default(),
        ));
        assert_eq!(terminals.matches("<TerminalMemberVariable ").count(), 11);
    }

    #[test]
    fn attribute_text_is_escaped() {
        assert_eq!(escape(r#"a<b & "c">"#), "a&lt;b &amp; &quot;c&quot;&gt;");
    }
}
