//! Embeds the shipped weights (`assets/weights/*.safetensors` at the workspace root) when they
//! exist, so that the binary runs without a weights directory.

use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let weights = manifest.join("../../assets/weights");
    println!("cargo:rerun-if-changed={}", weights.display());
    let mut code = String::new();
    for (constant, file) in [
        ("KEYFRAME", "keyframe.safetensors"),
        ("EXTRACTOR", "extractor.safetensors"),
        ("VERIFIER", "verifier.safetensors"),
    ] {
        let path = weights.join(file);
        println!("cargo:rerun-if-changed={}", path.display());
        let value = match path.canonicalize() {
            Ok(path) => format!("Some(include_bytes!({:?}))", path.display().to_string()),
            Err(_) => "None".to_string(),
        };
        code.push_str(&format!(
            "/// The shipped {file}, if it existed at build time.\npub const {constant}: Option<&[u8]> = {value};\n"
        ));
    }
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("set by cargo"));
    std::fs::write(out.join("embedded_weights.rs"), code).expect("OUT_DIR is writable");
}
