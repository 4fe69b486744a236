//! FreeInstance frees every FMU state the instance handed out and the importer did not free
//! (issue 9 item 8: 2,000 instances that each took one state grew the process by 50 MB). This
//! file is its own test binary, so the process-wide count of live states is this test's alone.

use std::ptr::null_mut;
use tmf::fmi::ffi::into_handle;
use tmf::fmi::fmi2::{
    fmi2EnterInitializationMode, fmi2ExitInitializationMode, fmi2FreeInstance, fmi2GetFMUstate,
    fmi2SetupExperiment,
};
use tmf::fmi::fmi3::{
    fmi3EnterInitializationMode, fmi3ExitInitializationMode, fmi3FreeInstance, fmi3GetFMUState,
};
use tmf::fmi::instance::{live_saved_states, Instance, LogSink, Logger};
use tmf::fmi::model::TmfModel;
use tmf::fmi::{ExportOptions, FmiVersion};
use tmf::Layout;

/// Resident set size of this process [bytes], from /proc/self/statm.
fn rss_bytes() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("Linux /proc");
    let pages: usize = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

fn instance(layout: &Layout, version: FmiVersion) -> *mut std::ffi::c_void {
    let model = TmfModel::of_version(layout, version, ExportOptions::default()).unwrap();
    let logger = Logger::new(LogSink::Memory(Vec::new()), "leak", false);
    into_handle(Box::new(Instance::new(model, logger, version)))
}

#[test]
fn free_instance_frees_the_states_the_importer_kept() {
    let layout = Layout::builtin("ref24").unwrap();
    let baseline = live_saved_states();
    let rss_before = rss_bytes();
    for k in 0..2000 {
        let version = if k % 2 == 0 {
            FmiVersion::Fmi2
        } else {
            FmiVersion::Fmi3
        };
        let c = instance(&layout, version);
        let mut state = null_mut();
        match version {
            FmiVersion::Fmi2 => {
                assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
                assert_eq!(fmi2EnterInitializationMode(c), 0);
                assert_eq!(fmi2ExitInitializationMode(c), 0);
                assert_eq!(fmi2GetFMUstate(c, &mut state), 0);
                assert_eq!(live_saved_states(), baseline + 1);
                fmi2FreeInstance(c);
            }
            FmiVersion::Fmi3 => {
                assert_eq!(
                    fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                    0
                );
                assert_eq!(fmi3ExitInitializationMode(c), 0);
                assert_eq!(fmi3GetFMUState(c, &mut state), 0);
                assert_eq!(live_saved_states(), baseline + 1);
                fmi3FreeInstance(c);
            }
        }
        assert!(!state.is_null());
        assert_eq!(
            live_saved_states(),
            baseline,
            "instance {k} left its state behind"
        );
    }
    // A ref24 state holds the interval plan (24 x 100 levels): 2,000 leaked states are > 38 MB.
    let growth = rss_bytes().saturating_sub(rss_before);
    assert!(growth < 16 << 20, "RSS grew by {} MB", growth >> 20);
}
