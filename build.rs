//! Build script: generates the C header of the exported FMI ABI with cbindgen, so a test can check
//! every exported symbol against the official `fmi2Functions.h` typedefs.
fn main() {
    println!("cargo:rerun-if-changed=src/fmi");
    println!("cargo:rerun-if-changed=build.rs");
    let crate_dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let out_dir = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    let config = cbindgen::Config {
        language: cbindgen::Language::C,
        include_guard: Some("TMF_FMI2_GENERATED_H".into()),
        ..Default::default()
    };
    match cbindgen::Builder::new()
        .with_crate(&crate_dir)
        .with_config(config)
        .generate()
    {
        Ok(bindings) => {
            bindings.write_to_file(format!("{out_dir}/tmf_fmi2.h"));
        }
        Err(e) => println!("cargo:warning=cbindgen could not generate the FMI header: {e}"),
    }
}
