//! Build script: finds SUMO 1.28.0 (libsumocpp), provisions the pinned wheel if needed, compiles
//! the C++ shim in `cpp/`, links libsumocpp with an rpath, and (feature `bindgen`) regenerates
//! the Rust declarations of the shim.
//!
//! Where SUMO is looked for, in order:
//! 1. `SUMO_SYS_LIB_DIR` + `SUMO_SYS_INCLUDE_DIR` (explicit override; both must be set);
//! 2. `SUMO_HOME` (`lib64/` or `lib/`, and `include/`);
//! 3. the Python `sumo` package of an installed `eclipse-sumo` wheel (interpreter: `PYTHON`,
//!    default `python3`);
//! 4. the project cache `${GRIT_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/grit-sumo}/eclipse-sumo-1.28.0`,
//!    which is provisioned with `pip install --no-deps --target` when absent (disabled by
//!    `GRIT_SUMO_NO_DOWNLOAD=1`).

use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

const SUMO_VERSION: &str = "1.28.0";

const ENV_VARS: &[&str] = &[
    "SUMO_SYS_LIB_DIR",
    "SUMO_SYS_INCLUDE_DIR",
    "SUMO_HOME",
    "PYTHON",
    "GRIT_CACHE_DIR",
    "XDG_CACHE_HOME",
    "HOME",
    "GRIT_SUMO_NO_DOWNLOAD",
    "GRIT_BINDINGS_OUT",
    "LIBCLANG_PATH",
];

/// A SUMO installation usable for linking.
struct Found {
    how: String,
    lib_dir: PathBuf,
    include_dir: PathBuf,
    /// The `sumo/` directory with `bin/` (for netconvert and sumo at run time), if known.
    home: Option<PathBuf>,
}

fn main() {
    for v in ENV_VARS {
        println!("cargo:rerun-if-env-changed={v}");
    }
    println!("cargo:rerun-if-changed=cpp/grit_shim.h");
    println!("cargo:rerun-if-changed=cpp/grit_shim.cpp");
    println!("cargo:rerun-if-changed=build.rs");
    embed_data();

    let found = match find_sumo() {
        Ok(f) => f,
        Err(tried) => {
            eprintln!("error: could not find or provision SUMO {SUMO_VERSION} (libsumocpp).");
            for t in &tried {
                eprintln!("  - {t}");
            }
            eprintln!(
                "Set SUMO_SYS_LIB_DIR and SUMO_SYS_INCLUDE_DIR (directories of libsumocpp.so and of libsumo/*.h), \
                 or SUMO_HOME (a SUMO {SUMO_VERSION} installation), or install the wheel \
                 (`pip install eclipse-sumo=={SUMO_VERSION}`, interpreter from PYTHON), or make pip available so \
                 the build can provision it into GRIT_CACHE_DIR (default ${{XDG_CACHE_HOME:-$HOME/.cache}}/grit-sumo); \
                 GRIT_SUMO_NO_DOWNLOAD=1 disables provisioning."
            );
            std::process::exit(1);
        }
    };
    check_version(&found);

    let lib = found.lib_dir.canonicalize().unwrap_or(found.lib_dir.clone());
    let inc = found
        .include_dir
        .canonicalize()
        .unwrap_or(found.include_dir.clone());

    cc::Build::new()
        .cpp(true)
        .std("c++17")
        .file("cpp/grit_shim.cpp")
        .include("cpp")
        .include(&inc)
        .warnings(true)
        .flag_if_supported("-Wno-unused-parameter")
        .compile("grit_shim");

    println!("cargo:rustc-link-search=native={}", lib.display());
    println!("cargo:rustc-link-lib=dylib=sumocpp");
    println!("cargo:rustc-link-arg=-Wl,-rpath,{}", lib.display());
    println!("cargo:lib_dir={}", lib.display());
    println!("cargo:include_dir={}", inc.display());
    let home = found.home.as_ref().map(|h| h.canonicalize().unwrap_or(h.clone()));
    println!(
        "cargo:rustc-env=GRIT_SUMO_HOME={}",
        home.as_ref().map(|h| h.display().to_string()).unwrap_or_default()
    );
    println!("cargo:rustc-env=GRIT_SUMO_FOUND_BY={}", found.how);

    #[cfg(feature = "bindgen")]
    generate_bindings();
}

/// The directories whose files are built into the binary (`src/embedded.rs`): the scenarios
/// and the default models.
const EMBEDDED_DIRS: &[&str] = &["sumo_nets", "scenarios", "models"];

/// Writes `$OUT_DIR/embedded_data.rs`: every file under [`EMBEDDED_DIRS`] (hidden files and
/// `*.tmp` left out), sorted by path, as `(path relative to the repository, include_bytes!)`.
/// The file names the data by `CARGO_MANIFEST_DIR` and the relative path, not by this
/// checkout's absolute path, so that two checkouts sharing a `CARGO_TARGET_DIR` (where cargo
/// may keep one build-script output for both) each read their own files, and a removed one
/// leaves the other building.
fn embed_data() {
    let root = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in EMBEDDED_DIRS {
        println!("cargo:rerun-if-changed={dir}");
        collect_files(&root.join(dir), &mut files);
    }
    let mut rel: Vec<String> = files
        .into_iter()
        .filter_map(|abs| {
            let r = abs.strip_prefix(&root).ok()?;
            let parts: Vec<String> = r
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            Some(parts.join("/"))
        })
        .collect();
    rel.sort();
    let mut out = String::from(
        "// Generated by build.rs (embed_data): the repository's scenarios and models.\n\
         pub(crate) static FILES: &[(&str, &[u8])] = &[\n",
    );
    for r in &rel {
        out.push_str(&format!(
            "    ({r:?}, include_bytes!(concat!(env!(\"CARGO_MANIFEST_DIR\"), {:?}))),\n",
            format!("/{r}")
        ));
    }
    out.push_str("];\n");
    let dest = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("embedded_data.rs");
    if std::fs::read_to_string(&dest).ok().as_deref() != Some(out.as_str()) {
        std::fs::write(&dest, out).unwrap_or_else(|e| panic!("{}: {e}", dest.display()));
    }
}

fn collect_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') || name.ends_with(".tmp") {
            continue;
        }
        let path = e.path();
        if path.is_dir() {
            collect_files(&path, out);
        } else if path.is_file() {
            out.push(path);
        }
    }
}

fn env_path(name: &str) -> Option<PathBuf> {
    env::var_os(name).filter(|v| !v.is_empty()).map(PathBuf::from)
}

fn has_lib(dir: &Path) -> bool {
    dir.join("libsumocpp.so").is_file()
}

fn has_headers(dir: &Path) -> bool {
    dir.join("libsumo").join("libsumo.h").is_file()
}

/// Checks a `sumo/` home directory (lib64 or lib, include).
fn from_home(home: &Path, how: &str) -> Result<Found, String> {
    let lib = [home.join("lib64"), home.join("lib")]
        .into_iter()
        .find(|d| has_lib(d))
        .ok_or_else(|| {
            format!(
                "{how}: {} has no lib64/ or lib/ with libsumocpp.so",
                home.display()
            )
        })?;
    let inc = home.join("include");
    if !has_headers(&inc) {
        return Err(format!(
            "{how}: {} has no include/libsumo/libsumo.h",
            home.display()
        ));
    }
    Ok(Found {
        how: how.to_string(),
        lib_dir: lib,
        include_dir: inc,
        home: Some(home.to_path_buf()),
    })
}

fn python() -> String {
    env::var("PYTHON")
        .ok()
        .filter(|p| !p.is_empty())
        .unwrap_or_else(|| "python3".into())
}

fn cache_root() -> Option<PathBuf> {
    if let Some(d) = env_path("GRIT_CACHE_DIR") {
        return Some(d);
    }
    if let Some(d) = env_path("XDG_CACHE_HOME") {
        return Some(d.join("grit-sumo"));
    }
    env_path("HOME").map(|h| h.join(".cache").join("grit-sumo"))
}

fn find_sumo() -> Result<Found, Vec<String>> {
    let mut tried = Vec::new();

    // 1. Explicit override.
    match (env_path("SUMO_SYS_LIB_DIR"), env_path("SUMO_SYS_INCLUDE_DIR")) {
        (Some(lib), Some(inc)) => {
            if has_lib(&lib) && has_headers(&inc) {
                // The runtime home: SUMO_HOME if set, else the parent of the lib dir if it has bin/.
                let home = env_path("SUMO_HOME")
                    .or_else(|| lib.parent().map(Path::to_path_buf))
                    .filter(|h| h.join("bin").is_dir());
                return Ok(Found {
                    how: "SUMO_SYS_LIB_DIR/SUMO_SYS_INCLUDE_DIR".into(),
                    lib_dir: lib,
                    include_dir: inc,
                    home,
                });
            }
            tried.push(format!(
                "SUMO_SYS_LIB_DIR={} / SUMO_SYS_INCLUDE_DIR={}: need libsumocpp.so and libsumo/libsumo.h there",
                lib.display(),
                inc.display()
            ));
        }
        (None, None) => tried.push("SUMO_SYS_LIB_DIR + SUMO_SYS_INCLUDE_DIR: not set".into()),
        _ => tried.push("SUMO_SYS_LIB_DIR + SUMO_SYS_INCLUDE_DIR: only one of the two is set".into()),
    }

    // 2. SUMO_HOME.
    match env_path("SUMO_HOME") {
        Some(home) => match from_home(&home, "SUMO_HOME") {
            Ok(f) => return Ok(f),
            Err(e) => tried.push(e),
        },
        None => tried.push("SUMO_HOME: not set".into()),
    }

    // 3. The Python `sumo` package.
    let py = python();
    match Command::new(&py)
        .args([
            "-c",
            "import os, sumo; print(os.path.dirname(os.path.abspath(sumo.__file__)))",
        ])
        .output()
    {
        Ok(out) if out.status.success() => {
            let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
            match from_home(&dir, "python package `sumo`") {
                Ok(f) => return Ok(f),
                Err(e) => tried.push(e),
            }
        }
        Ok(_) => tried.push(format!(
            "PYTHON={py}: `import sumo` failed (eclipse-sumo not installed)"
        )),
        Err(e) => tried.push(format!("PYTHON={py}: cannot run it ({e})")),
    }

    // 4. The project cache, provisioned with pip when absent.
    let Some(root) = cache_root() else {
        tried.push("GRIT_CACHE_DIR / XDG_CACHE_HOME / HOME: none set, no cache directory".into());
        return Err(tried);
    };
    let target = root.join(format!("eclipse-sumo-{SUMO_VERSION}"));
    let home = target.join("sumo");
    if let Ok(f) = from_home(&home, "project cache") {
        return Ok(f);
    }
    if env::var_os("GRIT_SUMO_NO_DOWNLOAD").is_some_and(|v| !v.is_empty() && v != "0") {
        tried.push(format!(
            "project cache {}: absent, and GRIT_SUMO_NO_DOWNLOAD is set",
            target.display()
        ));
        return Err(tried);
    }
    match provision(&py, &root, &target) {
        Ok(()) => match from_home(&home, "project cache (provisioned with pip)") {
            Ok(f) => Ok(f),
            Err(e) => {
                tried.push(e);
                Err(tried)
            }
        },
        Err(e) => {
            tried.push(e);
            Err(tried)
        }
    }
}

/// `pip install --no-deps --target <tmp> eclipse-sumo==1.28.0`, then renames `<tmp>` to `target`.
fn provision(py: &str, root: &Path, target: &Path) -> Result<(), String> {
    std::fs::create_dir_all(root).map_err(|e| format!("cannot create {}: {e}", root.display()))?;
    let tmp = root.join(format!(
        ".partial-eclipse-sumo-{SUMO_VERSION}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&tmp);
    println!(
        "cargo:warning=provisioning eclipse-sumo=={SUMO_VERSION} with pip into {} (about 150 MB, once)",
        target.display()
    );
    let status = Command::new(py)
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
            "--no-deps",
        ])
        .arg("--target")
        .arg(&tmp)
        .arg(format!("eclipse-sumo=={SUMO_VERSION}"))
        .status()
        .map_err(|e| format!("PYTHON={py}: cannot run `{py} -m pip` ({e})"))?;
    if !status.success() {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(format!(
            "`{py} -m pip install --no-deps --target {} eclipse-sumo=={SUMO_VERSION}` failed ({status})",
            tmp.display()
        ));
    }
    if target.exists() {
        let _ = std::fs::remove_dir_all(target);
    }
    std::fs::rename(&tmp, target)
        .map_err(|e| format!("cannot move {} to {}: {e}", tmp.display(), target.display()))
}

/// Checks that the SUMO found is the pinned version; warns otherwise.
fn check_version(found: &Found) {
    let Some(home) = &found.home else {
        println!(
            "cargo:warning=cannot check the SUMO version ({} has no bin/sumo next to it); {SUMO_VERSION} is pinned",
            found.lib_dir.display()
        );
        return;
    };
    let version = Command::new(home.join("bin").join("sumo"))
        .arg("--version")
        .output()
        .ok()
        .and_then(|o| {
            let text = String::from_utf8_lossy(&o.stdout).into_owned();
            // First line: "Eclipse SUMO sumo 1.28.0" (older: "... Version 1.15.0").
            text.lines()
                .find(|l| l.contains("SUMO"))
                .and_then(|l| l.split_whitespace().last().map(str::to_string))
        });
    match version {
        Some(v) if v == SUMO_VERSION => {}
        Some(v) => println!(
            "cargo:warning=SUMO at {} ({}) is version {v}, but grit-sumo pins {SUMO_VERSION}: results and bindings \
             may differ (unset SUMO_HOME / SUMO_SYS_* to use the pinned wheel)",
            home.display(),
            found.how
        ),
        None => println!(
            "cargo:warning=could not read the version of {} ({}); {SUMO_VERSION} is pinned",
            home.join("bin/sumo").display(),
            found.how
        ),
    }
}

/// Regenerates the shim's Rust declarations into `$OUT_DIR/ffi_generated.rs` (and into
/// `GRIT_BINDINGS_OUT` when set, which `.ci/check-bindings.sh` uses).
#[cfg(feature = "bindgen")]
fn generate_bindings() {
    let out_dir = PathBuf::from(env::var("OUT_DIR").expect("OUT_DIR"));
    let bindings = bindgen::Builder::default()
        .header("cpp/grit_shim.h")
        .allowlist_function("grit_.*")
        .allowlist_type("Grit.*")
        .allowlist_var("GRIT_.*")
        .default_enum_style(bindgen::EnumVariation::Consts)
        .prepend_enum_name(false)
        .formatter(bindgen::Formatter::Prettyplease)
        .layout_tests(true)
        .generate_comments(true)
        .raw_line("// Generated by bindgen from cpp/grit_shim.h; do not edit (regenerate: .ci/check-bindings.sh --update).")
        .generate()
        .expect("bindgen failed on cpp/grit_shim.h");
    let text = bindings.to_string();
    let path = out_dir.join("ffi_generated.rs");
    std::fs::write(&path, &text).expect("write bindings");
    if let Some(dest) = env_path("GRIT_BINDINGS_OUT") {
        std::fs::write(&dest, &text).unwrap_or_else(|e| panic!("write {}: {e}", dest.display()));
    }
}
