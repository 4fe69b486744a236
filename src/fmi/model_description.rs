//! `modelDescription.xml` (FMI 2.0 co-simulation) generated from the [`VariableTable`], and the
//! GUID that ties an FMU binary to it.
//!
//! The GUID is a 128-bit FNV-1a hash of the canonical layout JSON and of the generated
//! description with the GUID left out, so it changes whenever the layout or the interface
//! (variables, types, units, start values, capabilities) changes, and is the same on every
//! machine and toolchain (no `std` hasher, no timestamps).

use super::variables::{EnumType, Start, VarType, Variable, VariableTable, UNITS};
use super::MODEL_IDENTIFIER;
use crate::config::{ConfigError, Layout};
use crate::geometry::Geometry;
use crate::settings::TmfSettings;
use std::fmt::Write;

/// Placeholder that stands for the GUID while the text to be hashed is generated.
const GUID_PLACEHOLDER: &str = "{GUID}";

/// Log categories the FMU understands (fmi2SetDebugLogging), with their descriptions.
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    (
        "logEvents",
        "Control ticks and other events of the simulation",
    ),
    (
        "logStatusWarning",
        "Messages of calls that return fmi2Warning",
    ),
    ("logStatusError", "Messages of calls that return fmi2Error"),
    ("logAll", "All messages"),
];

/// The generated description and its GUID.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    pub guid: String,
    pub xml: String,
}

/// Validates `layout` and generates the model description of its FMU.
pub fn for_layout(layout: &Layout) -> Result<ModelDescription, ConfigError> {
    let geometry = Geometry::from_layout(layout)?;
    Ok(generate(
        layout,
        &VariableTable::new(&geometry.thruster_names, geometry.center_of_mass()),
    ))
}

/// Generates the model description of the FMU for `layout` with the variable table `table`.
pub fn generate(layout: &Layout, table: &VariableTable) -> ModelDescription {
    let template = render(layout, table);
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
    render_type_definitions(&mut x);
    render_log_categories(&mut x);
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

fn render_type_definitions(x: &mut String) {
    let _ = writeln!(x, "  <TypeDefinitions>");
    for enumeration in EnumType::ALL {
        let _ = writeln!(x, r#"    <SimpleType name="{}">"#, enumeration.type_name());
        let _ = writeln!(x, "      <Enumeration>");
        for (k, (name, description)) in enumeration.items().iter().enumerate() {
            let _ = writeln!(
                x,
                r#"        <Item name="{name}" value="{}" description="{}"/>"#,
                k + 1,
                escape(description)
            );
        }
        let _ = writeln!(x, "      </Enumeration>");
        let _ = writeln!(x, "    </SimpleType>");
    }
    let _ = writeln!(x, "  </TypeDefinitions>");
}

fn render_log_categories(x: &mut String) {
    let _ = writeln!(x, "  <LogCategories>");
    for (name, description) in LOG_CATEGORIES {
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
        v.var_type.element()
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
        generate(layout, &VariableTable::new(&names, [0.0; 3]))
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
        let mut table = VariableTable::new(&names, [0.0; 3]);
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
    fn attribute_text_is_escaped() {
        assert_eq!(escape(r#"a<b & "c">"#), "a&lt;b &amp; &quot;c&quot;&gt;");
    }
}
