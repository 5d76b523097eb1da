//! Builds the plain C++ implementation of the step (`benches/baseline/step.cpp`), the
//! yardstick of the step kernel, when the `cpp-baseline` feature is on; does nothing
//! otherwise (a plain `cargo build` needs no C++ compiler).

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    #[cfg(feature = "cpp-baseline")]
    baseline();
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
        .compile("quadspec_baseline");
    // glibc's vector math library (atan2 and asin of the 4- and 8-wide batches).
    println!("cargo:rustc-link-lib=mvec");
    println!("cargo:rustc-link-lib=m");
}
