//! Build script: generates the C header of the exported FMI ABI with cbindgen (from
//! `src/fmi/ffi.rs` only), so a test can check every exported symbol against the official
//! `fmi2Functions.h` typedefs. The FMI type names are not redefined: the header includes
//! `fmi2Functions.h` and uses its typedefs, so a C compiler sees any signature mismatch.
fn main() {
    println!("cargo:rerun-if-changed=src/fmi/ffi.rs");
    println!("cargo:rerun-if-changed=build.rs");
    let crate_dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let out_dir = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    let official_types = [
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
    let mut config = cbindgen::Config {
        language: cbindgen::Language::C,
        include_guard: Some("TMF_FMI2_GENERATED_H".into()),
        includes: vec!["fmi2Functions.h".into()],
        no_includes: true,
        usize_is_size_t: true,
        ..Default::default()
    };
    config.export.exclude = official_types.iter().map(|t| t.to_string()).collect();
    match cbindgen::Builder::new()
        .with_src(format!("{crate_dir}/src/fmi/ffi.rs"))
        .with_config(config)
        .generate()
    {
        Ok(bindings) => {
            bindings.write_to_file(format!("{out_dir}/tmf_fmi2.h"));
        }
        Err(e) => println!("cargo:warning=cbindgen could not generate the FMI header: {e}"),
    }
}
