//! The `tmf` command line as a user meets it (issue 9, items 4, 5, 9 and 11): bad input files,
//! output paths, sample counts and extreme settings give exit code 1 and a message naming the
//! file, line or setting, before anything is computed; nothing panics (exit code 101) or aborts.
//! `tmf allocate` reads a UTF-8 BOM and optional per-row centre-of-mass columns.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tmf(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tmf"))
        .args(args)
        .output()
        .expect("runs the tmf binary")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Exit code 1 with a message containing every one of `needles`.
fn assert_error(output: &Output, needles: &[&str]) {
    let message = stderr(output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    for needle in needles {
        assert!(message.contains(needle), "'{needle}' missing in: {message}");
    }
    assert!(!message.contains("panicked"), "{message}");
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tmf-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn write(name: &str, bytes: &[u8]) -> PathBuf {
    let path = scratch(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

fn allocate(input: &Path, output: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "allocate",
        "--method",
        "lp",
        "--modulator",
        "ideal",
        "--input",
        s(input),
        "--output",
        s(output),
    ];
    args.extend_from_slice(extra);
    tmf(&args)
}

/// The data rows of an output file without the `solve_us` column (wall-clock time).
fn read_rows(path: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let timing = header.iter().position(|h| *h == "solve_us").unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(k, _)| *k != timing)
                .map(|(_, v)| v.to_string())
                .collect()
        })
        .collect()
}

#[test]
fn csv_problems_name_the_file_and_the_line() {
    let out = scratch("out.csv");
    let bad_utf8 = write(
        "latin1.csv",
        b"Fx,Fy,Fz,Tx,Ty,Tz\n1,0,0,0,0,0\n2,0,0,0,0,0 \xb0\n",
    );
    assert_error(
        &allocate(&bad_utf8, &out, &[]),
        &["latin1.csv", "line 3", "UTF-8"],
    );
    let dir = scratch("");
    assert_error(&allocate(&dir, &out, &[]), &["is a directory"]);
    let missing = scratch("does-not-exist.csv");
    assert_error(&allocate(&missing, &out, &[]), &["does-not-exist.csv"]);
    let short = write("short.csv", b"Fx,Fy,Fz,Tx,Ty,Tz\n1,2,3\n");
    assert_error(&allocate(&short, &out, &[]), &["short.csv", "line 2", "Tx"]);
    let text = write("text.csv", b"Fx,Fy,Fz,Tx,Ty,Tz\n1,2,x,0,0,0\n");
    assert_error(&allocate(&text, &out, &[]), &["line 2", "Fz", "'x'"]);
    let header = write("header.csv", b"Fx,Fy,Fz,Tx,Ty\n");
    assert_error(&allocate(&header, &out, &[]), &["line 1", "missing Tz"]);
    let partial = write("partial.csv", b"Fx,Fy,Fz,Tx,Ty,Tz,com_x\n1,0,0,0,0,0,0\n");
    assert_error(&allocate(&partial, &out, &[]), &["com_y", "com_z"]);
    let nan_com = write(
        "nan_com.csv",
        b"Fx,Fy,Fz,Tx,Ty,Tz,com_x,com_y,com_z\n1,0,0,0,0,0,0,nan,0\n",
    );
    assert_error(&allocate(&nan_com, &out, &[]), &["line 2", "com_y"]);
    let good = write("good.csv", b"Fx,Fy,Fz,Tx,Ty,Tz\n1,0,0,0,0,0\n");
    assert_error(
        &allocate(&good, &scratch("no/such/dir/out.csv"), &[]),
        &["no/such/dir", "does not exist"],
    );
}

#[test]
fn blank_leading_lines_bare_cr_line_ends_and_invisible_bytes_are_named() {
    let out = scratch("out_blank.csv");
    // Blank lines before the header are skipped like blank data lines (was: "line 1: empty
    // file" for a file that is not empty).
    let leading = write(
        "leading.csv",
        b"\n\r\nFx,Fy,Fz,Tx,Ty,Tz\n6,-5,4,-2,1.5,-1\n",
    );
    let output = allocate(&leading, &out, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(read_rows(&out).len(), 1);
    let leading_bad = write("leading_bad.csv", b"\n\nFx,Fy,Fz,Tx,Ty\n");
    assert_error(
        &allocate(&leading_bad, &out, &[]),
        &["leading_bad.csv", "line 3", "missing Tz"],
    );
    let blank = write("blank.csv", b"\n \r\n\n");
    assert_error(&allocate(&blank, &out, &[]), &["blank.csv", "empty file"]);
    // Classic Mac OS line ends (was: "column '0' appears twice in the header").
    let bare_cr = write(
        "bare_cr.csv",
        b"Fx,Fy,Fz,Tx,Ty,Tz\r1,0,0,0,0,0\r2,0,0,0,0,0\r",
    );
    assert_error(
        &allocate(&bare_cr, &out, &[]),
        &["bare_cr.csv", "line 1", "carriage return", "LF or CRLF"],
    );
    // A NUL byte after a number is shown, not printed invisibly as '0'.
    let nul = write("nul.csv", b"Fx,Fy,Fz,Tx,Ty,Tz\n1,0,0,0,0,0\x00\n");
    assert_error(&allocate(&nul, &out, &[]), &["line 2", "Tz = '0\\0'"]);
}

#[test]
fn a_byte_order_mark_and_crlf_line_ends_are_accepted() {
    let plain = write("plain.csv", b"Fx,Fy,Fz,Tx,Ty,Tz\n6,-5,4,-2,1.5,-1\n");
    let bom = write(
        "bom.csv",
        b"\xef\xbb\xbfFx,Fy,Fz,Tx,Ty,Tz\r\n6,-5,4,-2,1.5,-1\r\n",
    );
    let (a, b) = (scratch("plain_out.csv"), scratch("bom_out.csv"));
    assert!(allocate(&plain, &a, &[]).status.success());
    let output = allocate(&bom, &b, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(read_rows(&a), read_rows(&b));
}

#[test]
fn centre_of_mass_columns_move_the_torque_reference_per_row() {
    // ref24 (no frame), LP1 + ideal modulation: ubar realises the command about each row's
    // centre of mass; B(c) is built here from the layout's positions and directions.
    let layout: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string("layouts/ref24.json").unwrap()).unwrap();
    let thrusters = layout["thrusters"].as_array().unwrap();
    let column = |i: usize, c: [f64; 3]| -> [f64; 6] {
        let v = |key: &str, k: usize| thrusters[i][key][k].as_f64().unwrap();
        let r = [
            v("position", 0) - c[0],
            v("position", 1) - c[1],
            v("position", 2) - c[2],
        ];
        let d = [v("direction", 0), v("direction", 1), v("direction", 2)];
        [
            d[0],
            d[1],
            d[2],
            r[1] * d[2] - r[2] * d[1],
            r[2] * d[0] - r[0] * d[2],
            r[0] * d[1] - r[1] * d[0],
        ]
    };
    let command = [6.0, -5.0, 4.0, -2.0, 1.5, -1.0];
    let centres = [[0.0, 0.0, 0.0], [0.03, -0.02, 0.05], [0.0, 0.0, 0.0]];
    let mut csv = String::from("com_x,Fx,Fy,Fz,Tx,Ty,Tz,com_y,com_z\n");
    for c in centres {
        csv += &format!("{},6,-5,4,-2,1.5,-1,{},{}\n", c[0], c[1], c[2]);
    }
    let input = write("com.csv", csv.as_bytes());
    let out = scratch("com_out.csv");
    let output = allocate(&input, &out, &["--layout", "ref24"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let rows = read_rows(&out);
    for (row, c) in rows.iter().zip(centres) {
        assert_eq!(row[0], "ok");
        let ubar: Vec<f64> = row[25..49].iter().map(|v| v.parse().unwrap()).collect();
        for (axis, commanded) in command.iter().enumerate() {
            let delivered: f64 = ubar
                .iter()
                .enumerate()
                .map(|(i, u)| column(i, c)[axis] * u)
                .sum();
            assert!(
                (delivered - commanded).abs() < 1e-6,
                "axis {axis} about {c:?}: {delivered}"
            );
        }
    }
    assert_ne!(
        rows[0][1..25],
        rows[1][1..25],
        "the assignment follows the CoM"
    );
    assert_eq!(rows[0], rows[2], "moving back restores the assignment");
}

#[test]
fn extreme_settings_are_refused_by_name_without_a_panic() {
    let good = write("extreme.csv", b"Fx,Fy,Fz,Tx,Ty,Tz\n1,0,0,0,0,0\n");
    let out = scratch("extreme_out.csv");
    let cases: [(&str, &str); 12] = [
        ("--f-ctrl", "1e-300"),
        ("--f-ctrl", "-1"),
        ("--f-pwm", "1e308"),
        ("--f-pwm", "nan"),
        ("--u-max", "1e300"),
        ("--u-max", "inf"),
        ("--t-mib", "-0.5"),
        ("--k1", "-1e308"),
        ("--k2", "1e300"),
        ("--qp-k", "nan"),
        ("--r-min", "2"),
        ("--u-cut", "1e12"),
    ];
    for (option, value) in cases {
        let output = allocate(&good, &out, &[option, value]);
        let name = option.trim_start_matches("--").replace('-', "_");
        assert_error(&output, &[&name]);
    }
    // Item 4: a slot plan of 24 x 1e9 cells is refused up front, naming both frequencies.
    let output = allocate(&good, &out, &["--f-ctrl", "1", "--f-pwm", "1e9"]);
    assert_error(&output, &["f_pwm", "f_ctrl", "4194304"]);
    let output = tmf(&["sweep", "--f-ctrl", "1", "--f-pwm", "1e9", "--samples", "3"]);
    assert_error(&output, &["f_pwm", "f_ctrl"]);
}

#[test]
fn sweep_takes_a_long_t_mib_with_the_grid_scaled_to_it() {
    // Found by an outside audit: the base settings were checked at f_ctrl = 10/3 Hz, so every
    // t_mib above 0.3 s was refused ("f_ctrl = 3.33 Hz exceeds 1/t_mib") although the default
    // grid (1/(60 t_mib) ... 1/(5 t_mib), 5/t_mib and 500/t_mib) and the given one are valid.
    let base = [
        "sweep",
        "--samples",
        "2",
        "--methods",
        "LP1",
        "--t-mib",
        "1",
    ];
    let output = tmf(&base);
    assert!(output.status.success(), "{}", stderr(&output));
    let mut given = base.to_vec();
    given.extend(["--f-ctrl", "0.5", "--f-pwm", "50"]);
    let output = tmf(&given);
    assert!(output.status.success(), "{}", stderr(&output));
    // A grid cell that breaks eq. 2.48 is still refused, naming the frequency given.
    let mut too_fast = base.to_vec();
    too_fast.extend(["--f-ctrl", "0.5", "2", "--f-pwm", "50"]);
    assert_error(&tmf(&too_fast), &["f_ctrl = 2 Hz", "1/t_mib = 1 Hz"]);
}

#[test]
fn sweep_and_analyze_check_arguments_and_output_paths_first() {
    let output = tmf(&["sweep", "--samples", "0"]);
    assert_error(&output, &["--samples", "0"]);
    let output = tmf(&["sweep", "--samples", "18446744073709551615"]);
    assert_error(&output, &["--samples"]);
    let started = std::time::Instant::now();
    let output = tmf(&[
        "sweep",
        "--json",
        "/missing/dir/s.json",
        "--samples",
        "20000",
    ]);
    assert_error(&output, &["/missing/dir", "does not exist"]);
    assert!(
        started.elapsed().as_secs_f64() < 20.0,
        "the path is checked before the sweep runs"
    );
    let output = tmf(&["analyze", "--layout", "cube8", "--json", "/missing/a.json"]);
    assert_error(&output, &["/missing"]);
    let output = tmf(&["analyze", "--layout", "cube8", "--u-max", "1e300"]);
    assert_error(&output, &["u_max"]);
    let output = tmf(&["analyze", "--layout", "cube8", "--plot-step", "1e-300"]);
    assert_error(&output, &["--plot-step"]);
    let output = tmf(&["analyze", "--layout", "/tmp"]);
    assert_error(&output, &["/tmp", "is a directory"]);
    // A small sweep prints no negative zeros.
    let output = tmf(&[
        "sweep",
        "--samples",
        "3",
        "--methods",
        "lp",
        "--f-ctrl",
        "3.3333333333333335",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let tables = String::from_utf8_lossy(&output.stdout);
    let negative_zero = tables
        .split('|')
        .map(str::trim)
        .any(|cell| cell.starts_with('-') && cell.parse::<f64>() == Ok(0.0));
    assert!(!negative_zero, "{tables}");
}

#[test]
fn control_characters_in_names_are_refused_naming_the_thruster() {
    let layout = r#"{"name":"pair","axes":["Fx"],"thrusters":[
        {"name":"T1","column":[1,0,0,0,0,0]},{"name":"T\u00012","column":[-1,0,0,0,0,0]}]}"#;
    let path = write("control.json", layout.as_bytes());
    let fmu = scratch("control.fmu");
    let output = tmf(&["fmu", "--layout", s(&path), "--output", s(&fmu)]);
    assert_error(&output, &["thruster", "T\\u{1}2", "U+0001"]);
    assert!(!fmu.exists());
}

#[test]
fn negative_counts_and_seeds_are_refused_naming_the_argument() {
    // Found by an outside audit: clap took '-5' for an unknown flag ("unexpected argument '-5'
    // found"), a message that names neither the option nor the problem.
    for args in [
        &["analyze", "--layout", "cube8", "--samples", "-5"][..],
        &["analyze", "--layout", "cube8", "--seed", "-1"],
        &["sweep", "--samples", "-1"],
        &["sweep", "--seed", "-3"],
        &["sweep", "--milp-node-limit", "-1"],
        &["sweep", "--scenario", "-2"],
    ] {
        let output = tmf(args);
        let message = stderr(&output);
        let option = args[args.len() - 2];
        assert!(!output.status.success(), "{args:?}");
        assert!(
            message.contains(&format!(
                "invalid value '{}' for '{option}",
                args[args.len() - 1]
            )),
            "{args:?}: {message}"
        );
        assert!(!message.contains("panicked"), "{message}");
    }
}

#[test]
fn analyze_json_keeps_every_layout_when_a_name_repeats() {
    // Found by an outside audit: `--layout cube8 --layout cube8` (or two files with the same
    // name) wrote the key "cube8" twice, and a JSON reader kept only one of the reports.
    let json = scratch("repeated.json");
    let output = tmf(&[
        "analyze",
        "--layout",
        "cube8",
        "--layout",
        "cube8",
        "--layout",
        "line2",
        "--samples",
        "10",
        "--no-redundancy",
        "--no-exact",
        "--json",
        s(&json),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = std::fs::read_to_string(&json).unwrap();
    let document: serde_json::Map<String, serde_json::Value> = serde_json::from_str(&text).unwrap();
    let keys: Vec<&str> = document.keys().map(String::as_str).collect();
    assert_eq!(keys.len(), 3, "{keys:?}");
    for key in ["cube8", "cube8#2", "line2"] {
        assert!(document[key]["I_c"].is_number(), "{key}: {text}");
    }
}

#[test]
fn sweep_names_the_frequency_pair_that_fails() {
    // Found by an outside audit: with several --f-ctrl / --f-pwm values the error read
    // "n_disc = f_pwm / f_ctrl = 111.11 is not an integer" without saying which pair.
    let output = tmf(&[
        "sweep",
        "--samples",
        "2",
        "--methods",
        "lp",
        "--f-ctrl",
        "1,3",
        "--f-pwm",
        "100",
    ]);
    assert_error(
        &output,
        &["--f-ctrl 3 with --f-pwm 100", "n_disc", "not an integer"],
    );
    let output = tmf(&[
        "sweep",
        "--samples",
        "2",
        "--methods",
        "lp",
        "--f-ctrl",
        "2,0",
        "--f-pwm",
        "100",
    ]);
    assert_error(&output, &["--f-ctrl 0 with --f-pwm", "f_ctrl = 0"]);
    // Errors that are not about the frequencies keep their plain message.
    let output = tmf(&["sweep", "--samples", "2", "--methods", "lp", "--u-max", "0"]);
    assert_error(&output, &["u_max = 0"]);
    assert!(!stderr(&output).contains("--f-ctrl"), "{}", stderr(&output));
}

#[test]
fn sweep_on_a_layout_without_pairs_says_how_to_choose_the_rows() {
    // The eleven default rows include LP3 and PI2, which need antagonistic pairs: on cube8 the
    // sweep refused with a message that did not mention --methods.
    let output = tmf(&["sweep", "--layout", "cube8", "--samples", "2"]);
    assert_error(&output, &["lp_counter", "antagonistic", "--methods"]);
    let output = tmf(&[
        "sweep",
        "--layout",
        "cube8",
        "--samples",
        "2",
        "--methods",
        "LP3",
    ]);
    assert_error(&output, &["lp_counter", "antagonistic"]);
    assert!(
        !stderr(&output).contains("default rows"),
        "{}",
        stderr(&output)
    );
    let output = tmf(&[
        "sweep",
        "--layout",
        "cube8",
        "--samples",
        "2",
        "--methods",
        "LP1,LP2,MILP1,QP1",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
}

#[test]
fn plots_stay_inside_the_plot_directory_whatever_the_layout_name() {
    // Found by an outside audit: the plot files were named after the layout, so a layout named
    // "sub/dir" failed after the whole analysis ("No such file or directory") and one named
    // "../x" wrote its plots beside the --plot directory.
    let layout = r#"{"name":"../up/x","axes":["Tz"],"thrusters":[
        {"name":"T1","column":[0,0,0,0,0,1]},{"name":"T2","column":[0,0,0,0,0,-1]}]}"#;
    let path = write("slashed.json", layout.as_bytes());
    let dir = scratch("plots_slashed");
    let output = tmf(&[
        "analyze",
        "--layout",
        s(&path),
        "--samples",
        "20",
        "--plot",
        s(&dir),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        names.contains(&".._up_x_distances.png".to_string()),
        "{names:?}"
    );
    assert!(!dir.parent().unwrap().join("up").exists());
}

#[test]
fn a_row_with_more_values_than_columns_is_refused_trailing_empty_fields_are_not() {
    // Found by an outside audit: `1,5,0,0,0,0,0` (a decimal comma for Fx = 1.5) was read as
    // Fx = 1, Fy = 5 without a word. The pair line2 (B = [1 -1], Fx only) with LP1 delivers
    // Fx = 1.5 N as u = (1.5, 0), the minimum-fuel solution of eq. 2.12.
    let out = scratch("comma_out.csv");
    let comma = write(
        "decimal_comma.csv",
        b"Fx,Fy,Fz,Tx,Ty,Tz\n1.5,0,0,0,0,0\n1,5,0,0,0,0,0\n",
    );
    assert_error(
        &allocate(&comma, &out, &["--layout", "line2"]),
        &["decimal_comma.csv", "line 3", "7 values", "6 columns"],
    );
    let trailing = write(
        "trailing_commas.csv",
        b"Fx,Fy,Fz,Tx,Ty,Tz\r\n1.5,0,0,0,0,0,,\r\n1.5,0,0,0,0,0, \r\n",
    );
    let output = allocate(&trailing, &out, &["--layout", "line2"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = std::fs::read_to_string(&out).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 2);
    for row in rows {
        let u1: f64 = row[column("u1")].parse().unwrap();
        let u2: f64 = row[column("u2")].parse().unwrap();
        assert!((u1 - 1.5).abs() < 1e-9 && u2 == 0.0, "{row:?}");
    }
}

#[test]
fn fmu_counts_one_thruster_in_the_singular() {
    let layout = write(
        "one_thruster.json",
        br#"{"name": "one", "axes": ["Fx"], "thrusters": [{"name": "a", "column": [1, 0, 0, 0, 0, 0]}]}"#,
    );
    let fmu = scratch("one_thruster.fmu");
    let output = tmf(&["fmu", "--layout", s(&layout), "--output", s(&fmu)]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("layout 'one', 1 thruster, GUID"),
        "{}",
        stderr(&output)
    );
}

#[test]
fn fmu_names_the_layout_file_whose_geometry_is_invalid() {
    // A layout that parses but whose geometry is refused (a repeated axis) was reported as
    // "invalid layout: ..." without the file; `analyze` names it.
    let layout = write(
        "repeated_axis.json",
        br#"{"name": "x", "axes": ["Fx", "Fx"], "thrusters": [
            {"name": "a", "column": [1, 0, 0, 0, 0, 0]},
            {"name": "b", "column": [-1, 0, 0, 0, 0, 0]}]}"#,
    );
    let fmu = scratch("repeated_axis.fmu");
    for extra in [
        &[][..],
        &["--model-description-only"][..],
        &["--fmi-version", "3"][..],
    ] {
        let mut args = vec!["fmu", "--layout", s(&layout), "--output", s(&fmu)];
        args.extend_from_slice(extra);
        let output = tmf(&args);
        assert_error(&output, &[s(&layout), "repeated wrench axis 'Fx'"]);
        assert!(!fmu.exists());
    }
}

#[test]
fn fmu_refuses_a_library_that_is_not_the_fmi_cdylib() {
    // Found by an outside audit: `--library` pointing at a text file, the tmf executable or
    // a directory's file gave an FMU (exit 0) that no importer can load.
    let fmu = scratch("wrong_library.fmu");
    let text = write("not_a_library.so", b"not an ELF file");
    let executable = env!("CARGO_BIN_EXE_tmf");
    for (library, needle) in [
        (s(&text), "not a 64-bit ELF shared library"),
        (executable, "does not export fmi2DoStep"),
    ] {
        let output = tmf(&["fmu", "--library", library, "--output", s(&fmu)]);
        assert_error(&output, &["--library", library, needle]);
        assert!(!fmu.exists());
    }
    let output = tmf(&[
        "fmu",
        "--fmi-version",
        "3",
        "--library",
        executable,
        "--output",
        s(&fmu),
    ]);
    assert_error(&output, &["does not export fmi3DoStep"]);
    let dir = scratch("");
    let output = tmf(&["fmu", "--library", s(&dir), "--output", s(&fmu)]);
    assert_error(&output, &["--library", "is a directory"]);
    // The cdylib next to the executable (the default) is accepted, for both versions.
    for version in ["2", "3"] {
        let output = tmf(&["fmu", "--fmi-version", version, "--output", s(&fmu)]);
        assert!(output.status.success(), "{}", stderr(&output));
        assert!(fmu.exists());
        std::fs::remove_file(&fmu).unwrap();
    }
}

#[test]
fn unavailable_thrusters_get_no_thrust_named_or_by_index() {
    // The failed-thruster mask through the CLI. Oracles: on line2 (B = [1 -1], Fx) without T1,
    // Fx = -1.5 N is u = (0, 1.5) and Fx = +1.5 N is out of reach, so the sign-preserving
    // fallback (eq. 2.42: 0 <= Fx <= 1.5) fires nothing; on ref24 without the +x thrusters
    // T13..T16 (direction +1, 0, 0), LP1 (eq. 2.12) cannot push along +x at all.
    let input = write(
        "mask.csv",
        b"Fx,Fy,Fz,Tx,Ty,Tz\n-1.5,0,0,0,0,0\n1.5,0,0,0,0,0\n",
    );
    let out = scratch("mask_out.csv");
    for mask in ["T1", "1", " T1 ,T1"] {
        let output = allocate(&input, &out, &["--layout", "line2", "--unavailable", mask]);
        assert!(output.status.success(), "{}", stderr(&output));
        let text = std::fs::read_to_string(&out).unwrap();
        let rows: Vec<Vec<&str>> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect())
            .collect();
        assert_eq!(rows[0][..3], ["ok", "0.000000000", "1.500000000"], "{mask}");
        assert_eq!(
            rows[1][..3],
            ["outside_envelope", "0.000000000", "0.000000000"],
            "{mask}"
        );
    }
    let layout: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string("layouts/ref24.json").unwrap()).unwrap();
    let (plus_x, names): (Vec<usize>, Vec<String>) = layout["thrusters"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .filter(|(_, t)| t["direction"] == serde_json::json!([1.0, 0.0, 0.0]))
        .map(|(i, t)| (i + 1, t["name"].as_str().unwrap().to_string()))
        .unzip();
    assert_eq!(plus_x.len(), 4);
    let push = write(
        "push.csv",
        b"Fx,Fy,Fz,Tx,Ty,Tz\n2,0,0,0,0,0\n-2,0,0,0,0,0\n",
    );
    let output = allocate(
        &push,
        &out,
        &["--layout", "ref24", "--unavailable", &names.join(",")],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let text = std::fs::read_to_string(&out).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows[0][0], "outside_envelope");
    assert!(
        ["ok", "dead_zone_corrected"].contains(&rows[1][0]),
        "{:?}",
        rows[1]
    );
    for i in plus_x {
        let k = header.iter().position(|h| *h == format!("u{i}")).unwrap();
        assert!(rows.iter().all(|row| row[k] == "0.000000000"), "u{i}");
    }
    for bad in ["T9", "0", "3", ""] {
        let output = allocate(&input, &out, &["--layout", "line2", "--unavailable", bad]);
        assert_error(
            &output,
            &["--unavailable", &format!("'{bad}'"), "line2", "1..=2"],
        );
    }
}

#[test]
fn comment_lines_are_skipped_and_a_commented_header_is_the_header() {
    // Found by an outside audit: numpy.savetxt(header="Fx,...") writes "# Fx,Fy,Fz,Tx,Ty,Tz"
    // by default, refused with "missing Fx; found '# Fx,...'", and a comment line between rows
    // failed with "Fx = '# c': invalid float literal". On line2 (B = [1 -1], Fx) LP1 delivers
    // Fx = 1.5 N as u = (1.5, 0) and Fx = -2 N as u = (0, 2).
    let out = scratch("comment_out.csv");
    let numpy = write(
        "numpy_default.csv",
        b"# Fx,Fy,Fz,Tx,Ty,Tz\n1.5,0,0,0,0,0\n  # a comment\n-2,0,0,0,0,0\n# end\n",
    );
    let leading = write(
        "leading_comments.csv",
        b"# written by a script\n#\nFx,Fy,Fz,Tx,Ty,Tz\r\n1.5,0,0,0,0,0\r\n# a comment\r\n-2,0,0,0,0,0\r\n",
    );
    for input in [&numpy, &leading] {
        let output = allocate(input, &out, &["--layout", "line2"]);
        assert!(output.status.success(), "{}", stderr(&output));
        let text = std::fs::read_to_string(&out).unwrap();
        let rows: Vec<Vec<&str>> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect())
            .collect();
        assert_eq!(rows.len(), 2, "{text}");
        assert_eq!(rows[0][1..3], ["1.500000000", "0.000000000"]);
        assert_eq!(rows[1][1..3], ["0.000000000", "2.000000000"]);
    }
    let only_comments = write("only_comments.csv", b"# nothing here\n# Fx,Fy\n");
    assert_error(
        &allocate(&only_comments, &out, &[]),
        &["only_comments.csv", "no header line", "comment"],
    );
}

#[test]
fn analyze_tables_of_tiny_thrusters_show_their_values() {
    // Found by the docs audit: u_max = 1e-9 N is valid, but the tables printed every distance
    // and fuel index with 2 fixed decimals: a row of 0.00. Each printed cell must read back as
    // the value of the same run's --json (the formatting keeps 3 significant digits).
    let json = scratch("tiny_analyze.json");
    let output = tmf(&[
        "analyze",
        "--layout",
        "cube8",
        "--samples",
        "50",
        "--u-max",
        "1e-9",
        "--no-redundancy",
        "--json",
        s(&json),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = String::from_utf8(output.stdout).unwrap();
    let values: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut checked = 0;
    for (k, line) in lines.iter().enumerate() {
        if !line.starts_with("layout ") {
            continue;
        }
        let symbols: Vec<&str> = line.split_whitespace().skip(1).collect();
        let cells: Vec<&str> = lines[k + 1].split_whitespace().skip(1).collect();
        for (symbol, cell) in symbols.iter().zip(&cells) {
            let want = values["cube8"][symbol].as_f64();
            let (Some(want), Ok(got)) = (want, cell.parse::<f64>()) else {
                continue;
            };
            // Counts (outside-envelope samples, failed LPs) do not scale with u_max.
            let count = symbol.ends_with("_outside") || *symbol == "lp_failures";
            if !count
                && (symbol.starts_with("I_d")
                    || symbol.starts_with("I_f")
                    || symbol.starts_with("I_v"))
            {
                assert!(want.abs() < 1e-6, "{symbol} = {want} scales with u_max");
                assert!(
                    (got - want).abs() <= 1e-2 * want.abs(),
                    "{symbol}: printed {cell}, is {want}"
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 20, "{checked} cells in\n{text}");
    let bounds = lines
        .iter()
        .find(|l| l.trim_start().starts_with("I_b_Tmax"))
        .unwrap();
    let printed: Vec<f64> = bounds
        .split_whitespace()
        .skip(1)
        .map(|c| c.parse().unwrap())
        .collect();
    let want = values["cube8"]["I_b_Tmax"].as_array().unwrap();
    for (got, want) in printed.iter().zip(want) {
        let want = want.as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-2 * want.abs(),
            "I_b_Tmax: {bounds} vs {want}"
        );
    }
}

#[test]
fn fmu_output_paths_are_checked_like_the_other_subcommands() {
    // Found by the docs audit (README: every subcommand checks its output paths before it
    // computes anything): `tmf fmu` reported a missing directory only as the operating
    // system's "No such file or directory (os error 2)" and a directory as "os error 21".
    for extra in [&[][..], &["--model-description-only"][..]] {
        let mut args = vec!["fmu", "--layout", "line2", "--output", "/missing/dir/t.fmu"];
        args.extend_from_slice(extra);
        assert_error(&tmf(&args), &["/missing/dir", "does not exist"]);
        let dir = std::env::temp_dir();
        let shown = dir.display().to_string();
        let mut args = vec!["fmu", "--layout", "line2", "--output", &shown];
        args.extend_from_slice(extra);
        assert_error(&tmf(&args), &[&shown, "is a directory"]);
    }
}

#[test]
fn a_non_finite_component_is_invalid_input_also_where_the_layout_does_not_control_it() {
    // Found by the docs audit: line2 controls only Fx; a NaN or inf Tz was dropped with the
    // uncontrolled components and the row allocated with status ok, while the FMU and the
    // library pipeline (Tmf) switch every thruster off with status invalid_input for the same
    // command (README: "invalid_input (3: NaN/inf wrench, all thrusters off)").
    let input = write(
        "uncontrolled_nan.csv",
        b"Fx,Fy,Fz,Tx,Ty,Tz\n1,0,0,0,0,nan\n1,0,0,0,0,inf\n1,0,0,0,0,0\n",
    );
    let out = scratch("uncontrolled_nan_out.csv");
    let output = allocate(&input, &out, &["--layout", "line2"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let rows = read_rows(&out);
    for row in &rows[..2] {
        assert_eq!(
            row[..3],
            ["invalid_input", "0.000000000", "0.000000000"],
            "{row:?}"
        );
    }
    assert_eq!(rows[2][..3], ["ok", "1.000000000", "0.000000000"]);
}

#[test]
fn thrusts_of_tiny_thrusters_keep_their_digits_in_the_output() {
    // Found by the docs audit: u_max down to 1e-9 N is valid, but the thrust columns had 9 fixed
    // decimals, so every thrust of a 1e-9 N thruster came out as 0.000000000 or 0.000000001.
    // line2 (B = [1 -1]) by hand: LP1 of Fx = 8e-10 N is u = (8e-10, 0), of Fx = -6.66e-10 N
    // u = (0, 6.66e-10), both above u_dead = f_ctrl t_mib u_max = 5e-10 N, and the `ideal`
    // modulator delivers them as they are. At the default u_max the format stays.
    let input = write(
        "tiny_thrusters.csv",
        b"Fx,Fy,Fz,Tx,Ty,Tz\n8e-10,0,0,0,0,0\n-6.66e-10,0,0,0,0,0\n",
    );
    let out = scratch("tiny_thrusters_out.csv");
    let output = allocate(&input, &out, &["--layout", "line2", "--u-max", "1e-9"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let column = |row: usize, name: &str| -> f64 {
        let k = header.iter().position(|h| *h == name).unwrap();
        lines[row].split(',').nth(k).unwrap().parse().unwrap()
    };
    let expected = [
        (
            1,
            [
                ("u1", 8e-10),
                ("u2", 0.0),
                ("ubar1", 8e-10),
                ("fuel", 8e-10),
                ("raw1", 8e-10),
            ],
        ),
        (
            2,
            [
                ("u1", 0.0),
                ("u2", 6.66e-10),
                ("ubar2", 6.66e-10),
                ("fuel", 6.66e-10),
                ("raw2", 6.66e-10),
            ],
        ),
    ];
    for (row, cells) in expected {
        for (name, want) in cells {
            let got = column(row, name);
            assert!(
                (got - want).abs() <= 1e-8 * 1e-9,
                "row {row} {name}: {got} vs {want} in {text}"
            );
        }
    }
    let normal = write(
        "normal_thrusters.csv",
        b"Fx,Fy,Fz,Tx,Ty,Tz\n1.5,0,0,0,0,0\n",
    );
    let output = allocate(&normal, &out, &["--layout", "line2"]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(
        read_rows(&out)[0][..3],
        ["ok", "1.500000000", "0.000000000"]
    );
}

#[test]
fn a_commented_header_with_a_mistake_is_named_with_its_line() {
    // Found by the docs audit: a commented header that does not parse (a missing axis, com_x
    // without com_y/com_z) was skipped as an ordinary comment, so the first data row was taken
    // as the header and the error blamed it: "line 2: column '0' appears twice in the header".
    let out = scratch("commented_mistake_out.csv");
    let cases: [(&str, &[u8], &[&str]); 3] = [
        (
            "commented_missing_tz.csv",
            b"# Fx,Fy,Fz,Tx,Ty\n1,0,0,0,0.5\n",
            &["line 1", "missing Tz", "line 2"],
        ),
        (
            "commented_com_x_only.csv",
            b"# written by a script\n# Fx,Fy,Fz,Tx,Ty,Tz,com_x\n1,0,0,0,0.5,-0.5,0\n",
            &[
                "line 2",
                "com_x,com_y,com_z",
                "missing com_y, com_z",
                "line 3",
            ],
        ),
        (
            "commented_only_mistake.csv",
            b"# Fx,Fy,Fz,Tx,Ty\n",
            &["no header line", "line 1", "missing Tz"],
        ),
    ];
    for (name, text, needles) in cases {
        let input = write(name, text);
        let mut expected = vec![name];
        expected.extend_from_slice(needles);
        assert_error(&allocate(&input, &out, &["--layout", "line2"]), &expected);
    }
    // A comment that names a column but is no header attempt stays a comment when the real
    // header follows (line2: Fx = 1.5 N is u = (1.5, 0)).
    let input = write(
        "commented_partial_then_header.csv",
        b"# Fx,Fy\nFx,Fy,Fz,Tx,Ty,Tz\n1.5,0,0,0,0,0\n",
    );
    let output = allocate(&input, &out, &["--layout", "line2"]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(
        read_rows(&out)[0][..3],
        ["ok", "1.500000000", "0.000000000"]
    );
}

#[test]
fn sweep_rows_name_the_thesis_labels_and_refuse_a_weight_on_a_method_without_one() {
    // Found by an outside audit: `--methods PI` listed only the method names although thesis
    // labels are accepted, and `lp:0.5` silently dropped the weight (only QP has k, eq. 2.41).
    let json = scratch("rows.json");
    let sweep = |methods: &str| {
        tmf(&[
            "sweep",
            "--samples",
            "2",
            "--methods",
            methods,
            "--json",
            s(&json),
        ])
    };
    assert_error(
        &sweep("PI"),
        &["'PI'", "pinv", "thesis label", "PI1", "MILP3"],
    );
    assert_error(&sweep("lp:0.5"), &["lp:0.5", "only for qp"]);
}

/// A NaN row is an all-off interval, as in the FMU: `ubar` 0, and the stateful modulators start
/// the next row from rest. Rows of Fx = 9 N on `line2` (LP1: u1 = 9 N) at 1 Hz with 10 slots and
/// t_mib = 5 slots (the sigma-delta block clock restarts with every row), so the row after the
/// NaN row delivers what the first row did. The CLI reported 8 N (sigma-delta) and 6 N (PWPF)
/// for the NaN row, firing on the charged integrator and filter, where the FMU fires nothing.
#[test]
fn a_nan_row_fires_nothing_and_the_next_row_starts_from_rest() {
    let input = write(
        "nan_row.csv",
        b"Fx,Fy,Fz,Tx,Ty,Tz\n9,0,0,0,0,0\n9,0,0,0,0,0\nnan,0,0,0,0,0\n9,0,0,0,0,0\n",
    );
    for modulator in ["pwpf", "sigma_delta"] {
        let output = scratch(&format!("nan_row_{modulator}.out.csv"));
        let run = tmf(&[
            "allocate",
            "--layout",
            "line2",
            "--method",
            "lp",
            "--modulator",
            modulator,
            "--r-min",
            "0.05",
            "--f-ctrl",
            "1",
            "--f-pwm",
            "10",
            "--t-mib",
            "0.5",
            "--input",
            s(&input),
            "--output",
            s(&output),
        ]);
        assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
        let rows = read_rows(&output);
        let ubar1 = |row: &[String]| row[3].parse::<f64>().unwrap();
        assert_eq!(rows[2][0], "invalid_input", "{modulator}");
        assert_eq!(ubar1(&rows[2]), 0.0, "{modulator}: the NaN row fired");
        assert!(ubar1(&rows[0]) > 0.0, "{modulator}: never fired");
        assert_eq!(
            ubar1(&rows[3]),
            ubar1(&rows[0]),
            "{modulator}: not from rest"
        );
    }
}

/// Thrusters at the small end of the documented `u_max` range keep their digits: LP1 on `line2`
/// assigns u = (F, 0) (hand derivation, B = [1 -1]) and the ideal modulator delivers it as the
/// mean thrust. With 9 decimals, F = 0.7 nN at u_max = 1 nN printed as `0.000000001` (43 %
/// off) and 3.3 uN at u_max = 10 uN as `0.000003300` (2 digits).
#[test]
fn tiny_thrusts_are_printed_with_their_digits() {
    for (u_max, force) in [("1e-9", 7e-10), ("1e-5", 3.3e-6), ("10", 3.3)] {
        let input = write(
            "tiny.csv",
            format!("Fx,Fy,Fz,Tx,Ty,Tz\n{force:e},0,0,0,0,0\n").as_bytes(),
        );
        let output = scratch(&format!("tiny_{u_max}.out.csv"));
        let run = allocate(&input, &output, &["--layout", "line2", "--u-max", u_max]);
        assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
        let row = &read_rows(&output)[0];
        // status, u1, u2, ubar1, ubar2, fuel, raw1, raw2 (solve_us dropped by read_rows)
        for (column, expected) in [(1, force), (2, 0.0), (3, force), (5, force), (6, force)] {
            let printed: f64 = row[column].parse().unwrap();
            assert!(
                (printed - expected).abs() <= 1e-9 * force,
                "u_max {u_max}: column {column} = {} for {expected:e}",
                row[column]
            );
        }
    }
}
