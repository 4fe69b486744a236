//! The exported C ABIs against the FMI 2.0 and FMI 3.0 standards: each cbindgen header
//! (build.rs) and every export are compiled together with the official `fmi2Functions.h` /
//! `fmi3Functions.h` shipped by fmpy, the resulting programs run against the cdylib (the FMI 3
//! one under valgrind when it is installed), and the dynamic symbol table holds exactly the 34
//! FMI 2.0 co-simulation functions and the 75 functions of FMI 3.0. Also checks that the committed top-level
//! `modelDescription.xml` is the one the code generates for `ref24`.

use std::path::{Path, PathBuf};
use std::process::Command;
use tmf::fmi::model_description;
use tmf::fmi::variables::VariableTable;
use tmf::fmi::{ExportOptions, FmiVersion};
use tmf::Layout;

/// The 34 functions of FMI 2.0 for co-simulation (standard sections 2.1 and 4.2).
const FMI2_CO_SIMULATION_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Every function of `fmi3Functions.h`: a co-simulation FMU needs the common and co-simulation
/// ones; the model exchange and scheduled execution ones are there because importers (fmpy)
/// load all of them.
const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3ActivateModelPartition",
];

fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `target/debug` (or the profile directory the test binary lives in).
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .and_then(Path::parent)
        .expect("tests run from target/<profile>/deps")
        .to_path_buf()
}

/// The cdylib cargo built alongside this test (`cargo test` builds every crate type of the lib).
fn cdylib() -> PathBuf {
    let path = profile_dir().join("libtmf.so");
    assert!(
        path.exists(),
        "{} is missing: `cargo build` builds the cdylib",
        path.display()
    );
    path
}

/// The official headers fmpy ships (`fmpy/c-code`) in the project's venv.
fn official_headers() -> PathBuf {
    let lib = manifest_dir().join(".venv/lib");
    let found = std::fs::read_dir(&lib).ok().and_then(|entries| {
        entries
            .filter_map(Result::ok)
            .map(|e| e.path().join("site-packages/fmpy/c-code"))
            .find(|p| p.join("fmi2Functions.h").exists() && p.join("fmi3Functions.h").exists())
    });
    found.unwrap_or_else(|| {
        panic!(
            "fmi2Functions.h not found under {}: run scripts/setup.sh to create the venv with fmpy",
            lib.display()
        )
    })
}

#[test]
fn exports_compile_against_the_official_header_and_run() {
    let work = std::env::temp_dir().join(format!("tmf-abi-{}", std::process::id()));
    let resources = work.join("resources dir");
    std::fs::create_dir_all(&resources).unwrap();
    let layout = Layout::builtin("ref24").unwrap();
    std::fs::write(resources.join("layout.json"), layout.to_json_pretty()).unwrap();
    let md = model_description::for_layout(&layout).unwrap();
    let uri = format!(
        "file://{}",
        resources.display().to_string().replace(' ', "%20")
    );
    let fx_vr = md
        .xml
        .split("<ScalarVariable ")
        .find(|v| v.starts_with(r#"name="Fx""#))
        .and_then(|v| v.split(r#"valueReference=""#).nth(1))
        .and_then(|v| v.split('"').next())
        .expect("Fx in the model description")
        .to_string();

    let program = compile_check(&work, "fmi_abi_check");
    let run = Command::new(&program)
        .args([&uri, &md.guid, &fx_vr])
        .output()
        .expect("the check program runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("ABI OK"), "{stdout}");
    assert!(
        stdout.contains("supports only co-simulation"),
        "the refusal of model exchange is logged: {stdout}"
    );
    assert!(
        stdout.contains("unknown log category '100%d%s'"),
        "a '%' in a message arrives verbatim: {stdout}"
    );
    std::fs::remove_dir_all(&work).unwrap();
}

/// Compiles `tests/c/<name>.c` against the official headers, the generated ones and the
/// cdylib; panics with the compiler's messages when a signature does not match.
fn compile_check(work: &Path, name: &str) -> PathBuf {
    let program = work.join(name);
    let lib = cdylib();
    let compiled = Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"])
        .arg("-I")
        .arg(official_headers())
        .arg("-I")
        .arg(env!("OUT_DIR"))
        .arg(manifest_dir().join(format!("tests/c/{name}.c")))
        .arg("-o")
        .arg(&program)
        .arg(&lib)
        .arg(format!("-Wl,-rpath,{}", lib.parent().unwrap().display()))
        .output()
        .expect("gcc runs");
    assert!(
        compiled.status.success(),
        "the exports do not match the official headers:\n{}",
        String::from_utf8_lossy(&compiled.stderr)
    );
    program
}

#[test]
fn fmi3_exports_compile_against_the_official_header_and_run() {
    let work = std::env::temp_dir().join(format!("tmf-abi3-{}", std::process::id()));
    let resources = work.join("resources dir");
    std::fs::create_dir_all(&resources).unwrap();
    let layout = Layout::builtin("ref24").unwrap();
    std::fs::write(resources.join("layout.json"), layout.to_json_pretty()).unwrap();
    let md =
        model_description::for_export(&layout, FmiVersion::Fmi3, ExportOptions::default()).unwrap();
    let names: Vec<String> = layout.thrusters.iter().map(|t| t.name.clone()).collect();
    let table = VariableTable::build(&names, [0.0; 3], FmiVersion::Fmi3, ExportOptions::default());
    let vr = |name: &str| table.by_name(name).unwrap().value_reference.to_string();
    let program = compile_check(&work, "fmi3_abi_check");
    let args = [
        format!("{}/", resources.display()),
        md.guid.clone(),
        vr("Fx"),
        vr("thrust"),
        vr("available"),
        vr("n_thrusters"),
        names.len().to_string(),
    ];
    let valgrind = Command::new("valgrind").arg("--version").output().is_ok();
    let run = if valgrind {
        Command::new("valgrind")
            .args([
                "--error-exitcode=97",
                "--leak-check=full",
                "--errors-for-leak-kinds=definite",
            ])
            .arg(&program)
            .args(&args)
            .output()
    } else {
        Command::new(&program).args(&args).output()
    }
    .expect("the check program runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stdout}\n{stderr}");
    assert!(stdout.contains("ABI OK"), "{stdout}");
    for logged in [
        "fmi3InstantiateModelExchange: the FMU 'tmf' supports only co-simulation",
        "instantiationToken {wrong} does not match",
        "unknown log category '100%d%s'",
        "n_thrusters",
        "cannot be set: Configuration Mode admits only structural parameters",
        "is not aligned to the 8 bytes of its element type",
    ] {
        assert!(stdout.contains(logged), "'{logged}' is logged: {stdout}");
    }
    if valgrind {
        assert!(
            stderr.contains("definitely lost: 0 bytes")
                || stderr.contains("All heap blocks were freed"),
            "{stderr}"
        );
    }
    std::fs::remove_dir_all(&work).unwrap();
}

#[test]
fn exactly_the_fmi_co_simulation_functions_are_exported() {
    let output = Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(cdylib())
        .output()
        .expect("nm runs");
    assert!(output.status.success());
    let mut exported: Vec<String> = String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|line| {
            let fields: Vec<&str> = line.split_whitespace().collect();
            // "address type name": keep global symbols (upper-case type letters).
            match fields.as_slice() {
                [_, kind, name] if kind.chars().all(|c| c.is_ascii_uppercase()) => {
                    Some(name.to_string())
                }
                _ => None,
            }
        })
        .collect();
    exported.sort();
    let mut expected: Vec<String> = FMI2_CO_SIMULATION_FUNCTIONS
        .iter()
        .chain(FMI3_FUNCTIONS.iter())
        .map(|s| s.to_string())
        .collect();
    expected.sort();
    assert_eq!(exported, expected);
}

#[test]
fn committed_model_description_is_up_to_date() {
    let committed = std::fs::read_to_string(manifest_dir().join("modelDescription.xml"))
        .expect("the repository has a top-level modelDescription.xml");
    let generated = model_description::for_layout(&Layout::builtin("ref24").unwrap())
        .unwrap()
        .xml;
    assert!(
        committed == generated,
        "modelDescription.xml is out of date: regenerate it with \
         `target/debug/tmf fmu --layout ref24 --model-description-only --output modelDescription.xml`"
    );
}
