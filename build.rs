//! Builds the plain C++ implementation of the step (`benches/baseline/step.cpp`), the
//! yardstick of the step kernel, when the `cpp-baseline` feature is on; does nothing
//! otherwise (a plain `cargo build` needs no C++ compiler); and tells the kernel
//! whether it may use the AVX-512 intrinsics (`quadspec_avx512`: x86-64 and Rust 1.89
//! or later, where they are stable).

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo::rustc-check-cfg=cfg(quadspec_avx512)");
    let x86_64 = std::env::var("CARGO_CFG_TARGET_ARCH").is_ok_and(|a| a == "x86_64");
    if x86_64 && rustc_minor().is_some_and(|minor| minor >= 89) {
        println!("cargo:rustc-cfg=quadspec_avx512");
    }
    #[cfg(feature = "cpp-baseline")]
    baseline();
}

/// The minor version of the compiler (`rustc 1.95.0 (...)` gives 95), or `None` when
/// it cannot be read (then the AVX-512 pack is left out: always safe).
fn rustc_minor() -> Option<u32> {
    let rustc = std::env::var_os("RUSTC")?;
    let out = std::process::Command::new(rustc)
        .arg("--version")
        .output()
        .ok()?;
    let text = String::from_utf8(out.stdout).ok()?;
    let version = text.split_whitespace().nth(1)?;
    let mut parts = version.split('.');
    (parts.next()? == "1").then_some(())?;
    parts.next()?.parse().ok()
}

#[cfg(feature = "cpp-baseline")]
fn baseline() {
    let source = "benches/baseline/step.cpp";
    println!("cargo:rerun-if-changed={source}");
    cc::Build::new()
        .cpp(true)
        .cpp_link_stdlib(None)
        .file(source)
        .flag("-std=c++17")
        .flag("-O3")
        .flag("-march=native")
        // sqrt as the instruction alone, without the branch that sets errno for a
        // negative argument (the kernel's sqrt has none either).
        .flag("-fno-math-errno")
        .compile("quadspec_baseline");
}
