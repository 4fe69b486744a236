//! Build script: generates the C headers of the exported FMI ABIs with cbindgen (from
//! `src/fmi/fmi2.rs` and `src/fmi/fmi3.rs`), so a test can check every exported symbol against
//! the official `fmi2Functions.h` / `fmi3Functions.h` typedefs. The FMI type names are not
//! redefined: each header includes the official one and uses its typedefs, so a C compiler sees
//! any signature mismatch.

const FMI2_TYPES: [&str; 14] = [
    "fmi2Component",
    "fmi2ComponentEnvironment",
    "fmi2FMUstate",
    "fmi2ValueReference",
    "fmi2Real",
    "fmi2Integer",
    "fmi2Boolean",
    "fmi2Char",
    "fmi2String",
    "fmi2Byte",
    "fmi2Status",
    "fmi2Type",
    "fmi2StatusKind",
    "fmi2CallbackFunctions",
];

const FMI3_TYPES: [&str; 29] = [
    "fmi3Instance",
    "fmi3InstanceEnvironment",
    "fmi3FMUState",
    "fmi3ValueReference",
    "fmi3Float32",
    "fmi3Float64",
    "fmi3Int8",
    "fmi3UInt8",
    "fmi3Int16",
    "fmi3UInt16",
    "fmi3Int32",
    "fmi3UInt32",
    "fmi3Int64",
    "fmi3UInt64",
    "fmi3Boolean",
    "fmi3Char",
    "fmi3String",
    "fmi3Byte",
    "fmi3Binary",
    "fmi3Clock",
    "fmi3Status",
    "fmi3DependencyKind",
    "fmi3IntervalQualifier",
    "fmi3LogMessageCallback",
    "fmi3IntermediateUpdateCallback",
    "fmi3ClockUpdateCallback",
    "fmi3LockPreemptionCallback",
    "fmi3UnlockPreemptionCallback",
    "fmi3InstantiateCoSimulationTYPE",
];

fn main() {
    println!("cargo:rerun-if-changed=src/fmi/fmi2.rs");
    println!("cargo:rerun-if-changed=src/fmi/fmi3.rs");
    println!("cargo:rerun-if-changed=build.rs");
    generate("fmi2", &FMI2_TYPES);
    generate("fmi3", &FMI3_TYPES);
}

/// Writes `$OUT_DIR/tmf_<abi>.h` from `src/fmi/<abi>.rs`.
fn generate(abi: &str, official_types: &[&str]) {
    let crate_dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let out_dir = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    let mut config = cbindgen::Config {
        language: cbindgen::Language::C,
        include_guard: Some(format!("TMF_{}_GENERATED_H", abi.to_uppercase())),
        includes: vec![format!("{abi}Functions.h")],
        no_includes: true,
        usize_is_size_t: true,
        ..Default::default()
    };
    config.export.exclude = official_types.iter().map(|t| t.to_string()).collect();
    match cbindgen::Builder::new()
        .with_src(format!("{crate_dir}/src/fmi/{abi}.rs"))
        .with_config(config)
        .generate()
    {
        Ok(bindings) => {
            bindings.write_to_file(format!("{out_dir}/tmf_{abi}.h"));
        }
        Err(e) => println!("cargo:warning=cbindgen could not generate the {abi} header: {e}"),
    }
}
