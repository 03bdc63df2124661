//! z3 discovery order: GRIT_Z3, PATH, the project cache (pip --target layout), and the error
//! when everything fails. One test, because it changes process-wide environment variables.

use grit_sumo::verify::z3::{find_z3, Z3_CACHE_NAME};
use std::os::unix::fs::PermissionsExt;

fn fake_z3(path: &std::path::Path) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, "#!/bin/sh\necho 'Z3 version 5.4.0 - 64 bit'\n").unwrap();
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

#[test]
fn discovery_order_and_errors() {
    let real = find_z3().expect("a z3 is available on this machine (cache or PATH)");
    let saved: Vec<(&str, Option<std::ffi::OsString>)> = ["GRIT_Z3", "PATH", "GRIT_CACHE_DIR"]
        .iter()
        .map(|k| (*k, std::env::var_os(k)))
        .collect();

    // 1. GRIT_Z3 wins, and a bad value is an error naming it.
    std::env::set_var("GRIT_Z3", &real);
    assert_eq!(find_z3().unwrap(), real);
    std::env::set_var("GRIT_Z3", "/nonexistent/z3");
    let e = find_z3().unwrap_err().to_string();
    assert!(e.contains("GRIT_Z3=/nonexistent/z3"), "{e}");
    std::env::remove_var("GRIT_Z3");

    // 2. The cache layout (bin/z3 inside the pip --target directory) when PATH has none.
    let tmp = tempfile::tempdir().unwrap();
    let empty_bin = tmp.path().join("emptybin");
    std::fs::create_dir_all(&empty_bin).unwrap();
    std::env::set_var("PATH", &empty_bin);
    let cache = tmp.path().join("cache");
    let fake = cache.join(Z3_CACHE_NAME).join("bin/z3");
    fake_z3(&fake);
    std::env::set_var("GRIT_CACHE_DIR", &cache);
    assert_eq!(find_z3().unwrap(), fake);

    // 3. PATH before the cache.
    let on_path = tmp.path().join("pathbin/z3");
    fake_z3(&on_path);
    std::env::set_var("PATH", on_path.parent().unwrap());
    assert_eq!(find_z3().unwrap(), on_path);

    // 4. Nothing anywhere and no python to provision with: an error naming the variables.
    std::env::set_var("PATH", &empty_bin);
    std::env::set_var("GRIT_CACHE_DIR", tmp.path().join("nocache"));
    let e = find_z3().unwrap_err().to_string();
    for v in ["GRIT_Z3", "PATH", "GRIT_CACHE_DIR", "z3-solver==5.4.0.0"] {
        assert!(e.contains(v), "{e} should name {v}");
    }

    for (k, v) in saved {
        match v {
            Some(v) => std::env::set_var(k, v),
            None => std::env::remove_var(k),
        }
    }
}
