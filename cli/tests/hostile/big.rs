//! Big and deep inputs, written at run time.

use super::*;

// ============================================================================ big and deep inputs (written at run time)

/// Writes `text` as `name` in the case's scratch directory; returns the path.
pub(crate) fn write_case(case: &str, name: &str, text: impl AsRef<[u8]>) -> PathBuf {
    let path = scratch(case).join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// `check` of a written model file against `expect` (positions in that file).
pub(crate) fn check_written(path: &Path, expect: Expect) -> Run {
    let r = ex(&[OsStr::new("check"), path.as_os_str()]);
    judge(&r, &path.to_string_lossy(), expect);
    r
}

#[test]
fn twenty_thousand_errors_show_fifty_and_a_count() {
    let bad: Vec<String> = (0..20_000).map(|i| format!("bogus_{i}")).collect();
    let path = write_case(
        "twenty_thousand_errors",
        "m.yaml",
        format!("{ONE}generate: [{}]\n", bad.join(", ")),
    );
    let r = ex(&[OsStr::new("check"), path.as_os_str()]);
    fails(&r, 2);
    let err = r.err();
    let shown = err.lines().filter(|l| l.starts_with("error:")).count();
    assert_eq!(shown, 50, "{}", excerpt(&err, 2000));
    assert!(
        err.trim_end()
            .ends_with("... and 19950 more errors not shown"),
        "{}",
        excerpt(&err[err.len().saturating_sub(400)..], 400)
    );
    assert!(err.len() < 64_000, "{} bytes for 50 errors", err.len());
    located(&r, &path.to_string_lossy(), 6, 12, "unknown quantity");
}

#[test]
fn a_megabyte_invalid_model_name_gives_a_bounded_message() {
    let path = write_case(
        "mb_invalid_name",
        "m.yaml",
        ONE.replace("hostile", &"a-".repeat(500_000)),
    );
    check_written(&path, at(1, 7, "not a valid identifier"));
}

#[test]
fn a_megabyte_valid_model_name_with_an_error_gives_a_bounded_message() {
    let text = ONE
        .replace("hostile", &"a".repeat(1_000_000))
        .replace("mass: 1,", "mass: -1,");
    let path = write_case("mb_valid_name", "m.yaml", text);
    check_written(&path, at(5, 23, "link mass is negative"));
}

#[test]
fn a_megabyte_unknown_key_gives_a_bounded_message() {
    let path = write_case(
        "mb_key",
        "m.yaml",
        format!("{ONE}{}: 1\n", "k".repeat(1_000_000)),
    );
    // YAML limits implicit keys to 1024 characters: a syntax error at the key's end.
    check_written(&path, at_line(6, "invalid YAML"));
}

#[test]
fn a_megabyte_quantity_name_gives_a_bounded_message() {
    let path = write_case(
        "mb_quantity",
        "m.yaml",
        format!("{ONE}generate: [{}]\n", "x".repeat(1_000_000)),
    );
    check_written(&path, at(6, 12, "unknown quantity"));
}

#[test]
fn megabyte_duplicate_link_names_give_a_bounded_message() {
    let long = "l".repeat(1_000_000);
    let text = format!(
        "{ONE}  - name: {long}\n    parent: rod\n    joint: {{ name: a, type: revolute, origin: {{ xyz: [0, 0, 0] }}, axis: [0, 1, 0] }}\n  - name: {long}\n    parent: rod\n    joint: {{ name: b, type: revolute, origin: {{ xyz: [0, 0, 0] }}, axis: [0, 1, 0] }}\n"
    );
    let path = write_case("mb_duplicate_links", "m.yaml", text);
    check_written(&path, at(9, 11, "duplicate link name"));
}

#[test]
fn a_megabyte_line_of_comment_is_fine() {
    let path = write_case(
        "mb_comment",
        "m.yaml",
        format!("# {}\n{ONE}", "c".repeat(1_000_000)),
    );
    check_written(&path, ok());
}

#[test]
fn a_megabyte_line_with_an_error_gives_a_bounded_snippet() {
    let text = ONE.replace(
        "izz: 0.001 } }",
        &format!("izz: 0.001 }} }} {}", "#".repeat(1_000_000)),
    );
    let text = text.replace("mass: 1,", "mass: -1,");
    let path = write_case("mb_line", "m.yaml", text);
    check_written(&path, at(5, 23, "link mass is negative"));
}

#[test]
fn a_million_comment_lines_are_fine() {
    let path = write_case(
        "million_lines",
        "m.yaml",
        format!("{}{ONE}", "#\n".repeat(1_000_000)),
    );
    let r = check_written(&path, ok());
    assert!(r.elapsed < hang_limit(10), "{:?}", r.elapsed);
}

#[test]
fn hundred_thousand_nested_flow_sequences() {
    let text = format!(
        "name: hostile\nlinks: {}{}\n",
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    let path = write_case("deep_flow", "m.yaml", text);
    check_written(&path, at(2, 8 + 64, "nested too deeply"));
}

#[test]
fn hundred_thousand_nested_flow_mappings() {
    let text = format!(
        "name: hostile\nlinks: {}1{}\n",
        "{a: ".repeat(100_000),
        "}".repeat(100_000)
    );
    let path = write_case("deep_flow_maps", "m.yaml", text);
    check_written(&path, at(2, 8 + 4 * 64, "nested too deeply"));
}

#[test]
fn hundred_thousand_unclosed_brackets() {
    let path = write_case(
        "unclosed_brackets",
        "m.yaml",
        format!("name: hostile\nlinks: {}\n", "[".repeat(100_000)),
    );
    check_written(&path, at(2, 8 + 64, "nested too deeply"));
}

#[test]
fn hundred_thousand_nested_block_sequences() {
    let path = write_case(
        "deep_block",
        "m.yaml",
        format!("name: hostile\nlinks:\n{}x\n", "- ".repeat(100_000)),
    );
    check_written(&path, at_line(3, ""));
}

#[test]
fn two_thousand_nested_block_mappings() {
    let mut text = String::from("name: hostile\nlinks:\n");
    for i in 0..2_000 {
        text.push_str(&" ".repeat(i + 1));
        text.push_str("a:\n");
    }
    let path = write_case("deep_block_maps", "m.yaml", text);
    check_written(&path, at(3, 2, "wrong type of value"));
}

#[test]
fn hundred_thousand_parentheses_in_a_length_expression() {
    let expr = format!(
        "\"{}shank.length{}\"",
        "(".repeat(100_000),
        ")".repeat(100_000)
    );
    let path = write_case(
        "deep_parens",
        "m.yaml",
        ONE.replace("xyz: [0, 0, 0]", &format!("xyz: [0, 0, {expr}]")),
    );
    let r = ex(&[
        OsStr::new("check"),
        path.as_os_str(),
        OsStr::new("--patient"),
        OsStr::new(THESIS),
    ]);
    judge(&r, &path.to_string_lossy(), at(4, 65, "nested too deeply"));
}

#[test]
fn hundred_thousand_unary_minuses_in_a_length_expression() {
    let expr = format!("\"{}shank.length\"", "-".repeat(100_000));
    let path = write_case(
        "deep_minus",
        "m.yaml",
        ONE.replace("xyz: [0, 0, 0]", &format!("xyz: [0, 0, {expr}]")),
    );
    let r = ex(&[
        OsStr::new("check"),
        path.as_os_str(),
        OsStr::new("--patient"),
        OsStr::new(THESIS),
    ]);
    judge(&r, &path.to_string_lossy(), any());
}

#[test]
fn hundred_thousand_nested_brackets_in_a_patient() {
    let text = format!(
        "name: p\nsex: male\nheight: 1.7\nmass: 60\nnotes: {}\n",
        "[".repeat(100_000)
    );
    let path = write_case("deep_patient", "p.yaml", text);
    let r = ex(&[
        OsStr::new("check"),
        OsStr::new(CASS5),
        OsStr::new("--patient"),
        path.as_os_str(),
    ]);
    judge(
        &r,
        &path.to_string_lossy(),
        at(5, 8 + 64, "nested too deeply"),
    );
}

#[test]
fn hundred_thousand_nested_json_lists() {
    let path = write_case("deep_json", "s.json", "[".repeat(100_000));
    let r = ex(&[
        OsStr::new("eval"),
        OsStr::new(PENDULUM),
        OsStr::new("--states"),
        path.as_os_str(),
    ]);
    judge(&r, &path.to_string_lossy(), at_line(1, ""));
}

#[test]
fn hundred_thousand_nested_json_objects() {
    let path = write_case(
        "deep_json_objects",
        "s.json",
        format!("[{}", "{\"q\": ".repeat(100_000)),
    );
    let r = ex(&[
        OsStr::new("eval"),
        OsStr::new(PENDULUM),
        OsStr::new("--states"),
        path.as_os_str(),
    ]);
    judge(&r, &path.to_string_lossy(), at_line(1, ""));
}

#[test]
fn a_million_joint_positions_in_one_state() {
    let q = vec!["0"; 1_000_000].join(",");
    let path = write_case(
        "million_q",
        "s.json",
        format!("[{{\"q\": [{q}], \"qd\": [0, 0]}}]"),
    );
    let r = ex(&[
        OsStr::new("eval"),
        OsStr::new(PENDULUM),
        OsStr::new("--states"),
        path.as_os_str(),
    ]);
    judge(
        &r,
        &path.to_string_lossy(),
        unplaced("`q` has 1000000 entries, expected 2"),
    );
}

/// Streams: 100 000 states are evaluated in bounded memory.
#[test]
fn hundred_thousand_states_stream() {
    let state = r#"{"q": [0.1, 0.2], "qd": [0.3, -0.4], "qdd": [1, 2], "tau": [0.5, 0]}"#;
    let mut text = String::from("[");
    for i in 0..100_000 {
        if i > 0 {
            text.push_str(",\n");
        }
        text.push_str(state);
    }
    text.push(']');
    let path = write_case("hundred_thousand_states", "s.json", text);
    let r = run_for(
        exodyn([
            OsStr::new("eval"),
            OsStr::new(PENDULUM),
            OsStr::new("--states"),
            path.as_os_str(),
        ]),
        hang_limit(40),
    );
    succeeds(&r);
    let results = r
        .stdout
        .windows(12)
        .filter(|w| w == b"\"total_mass\"")
        .count();
    assert_eq!(results, 100_000);
    assert!(
        r.peak_kib < 200 * 1024,
        "{}: peak resident memory {} KiB for a streamed evaluation",
        r.what,
        r.peak_kib
    );
}

#[test]
fn a_billion_laughs_bomb_wide_and_deep() {
    let mut text = String::from(
        "name: hostile\nlinks:\n  - &a [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n",
    );
    let mut prev = 'a';
    for k in "bcdefghijklmnopqrstu".chars() {
        text.push_str(&format!(
            "  - &{k} [{}]\n",
            vec![format!("*{prev}"); 10].join(", ")
        ));
        prev = k;
    }
    let path = write_case("laughs", "m.yaml", text);
    let r = check_written(&path, at(3, 5, "wrong type of value"));
    assert!(r.elapsed < hang_limit(5), "{:?}", r.elapsed);
}

#[test]
fn a_billion_laughs_bomb_in_a_patient() {
    let mut text = String::from("name: p\nsex: male\nheight: 1.7\nmass: 60\nnotes:\n  - &a [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n");
    let mut prev = 'a';
    for k in "bcdefghijklmnopqrstu".chars() {
        text.push_str(&format!(
            "  - &{k} [{}]\n",
            vec![format!("*{prev}"); 10].join(", ")
        ));
        prev = k;
    }
    let path = write_case("laughs_patient", "p.yaml", text);
    let r = ex(&[
        OsStr::new("check"),
        OsStr::new(CASS5),
        OsStr::new("--patient"),
        path.as_os_str(),
    ]);
    judge(&r, &path.to_string_lossy(), at_line(6, ""));
}

#[test]
fn the_largest_chain_checks_and_refuses_to_generate_quickly() {
    let dir = scratch("chain1000");
    let file = dir.join("chain.yaml");
    let c = ex(&[
        OsStr::new("chain"),
        OsStr::new("--n"),
        OsStr::new("1000"),
        OsStr::new("--out"),
        file.as_os_str(),
    ]);
    succeeds(&c);
    let r = ex(&[OsStr::new("check"), file.as_os_str()]);
    succeeds(&r);
    let g = ex(&[OsStr::new("generate"), file.as_os_str()]);
    fails(&g, 2);
    assert!(g.err().contains("too large"), "{}", g.err_excerpt());
}

/// A 500-link chain asking only for the mass matrix passes the node-limit estimate, so
/// the binary traces it: it must answer within the contract's timeout (and not take
/// gigabytes), or refuse up front. Slow by nature: up to the 20 s timeout.
#[test]
fn slow_a_model_under_the_node_limit_answers_in_time() {
    let dir = scratch("chain500_mass_matrix");
    let c = ex(&["chain", "--n", "500"]);
    succeeds(&c);
    let file = dir.join("chain.yaml");
    std::fs::write(&file, format!("{}generate: [mass_matrix]\n", c.out())).unwrap();
    let r = ex(&[OsStr::new("ops"), file.as_os_str()]);
    no_crash(&r);
    assert!(
        r.peak_kib < 2 * 1024 * 1024,
        "{}: peak resident memory {} KiB",
        r.what,
        r.peak_kib
    );
}
