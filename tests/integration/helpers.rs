//! Shared helpers for the integration tests.

use aag::labels::{FeatureVector, ModelBase, RawAspectData, Topology};

/// A one-object model base with one-feature sites ⟨x⟩.
pub fn object(name: &str, sites: &[u32]) -> RawAspectData {
    RawAspectData {
        object: name.into(),
        features: vec!["x".into()],
        topology: Topology::Circle { sites: sites.len() },
        sites: sites
            .iter()
            .map(|&x| Some(FeatureVector(vec![x])))
            .collect(),
        truth: None,
        directions: None,
        source: None,
    }
}

/// A model base of the given objects.
pub fn model_base(objects: Vec<RawAspectData>) -> ModelBase {
    ModelBase::new(objects).expect("valid model base")
}

/// The `aag` binary.
pub fn aag() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("aag").expect("the aag binary")
}

/// Runs `cmd`, asserts that it succeeds, and returns its standard output.
pub fn stdout_of(cmd: &mut assert_cmd::Command) -> String {
    let out = cmd.assert().success().get_output().stdout.clone();
    String::from_utf8(out).expect("UTF-8 standard output")
}

/// A sequence from runs of (value, length).
pub fn seq(parts: &[(u32, usize)]) -> Vec<u32> {
    parts
        .iter()
        .flat_map(|&(c, k)| std::iter::repeat_n(c, k))
        .collect()
}

/// Runs `aag ARGS --out OUT --quiet` and checks that it is refused as bad
/// input (exit 2) and leaves nothing at OUT.
pub fn refused_leaving_nothing(args: &[&str], out: &std::path::Path) {
    fails_with(aag().args(args).arg("--out").arg(out).arg("--quiet"), &[]);
    assert!(!out.exists(), "{args:?} left output behind");
}

/// Runs `cmd`, asserts that it exits with code 2 (bad input) without a
/// panic and that its standard error names every one of `needles`; returns
/// the standard error.
pub fn fails_with(cmd: &mut assert_cmd::Command, needles: &[&str]) -> String {
    let out = cmd.assert().code(2).get_output().stderr.clone();
    let stderr = String::from_utf8_lossy(&out).into_owned();
    assert!(!stderr.contains("panicked"), "{stderr}");
    for n in needles {
        assert!(stderr.contains(n), "stderr does not name {n:?}: {stderr}");
    }
    stderr
}
