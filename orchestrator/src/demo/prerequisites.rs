//! What `evalctl demo` needs from the machine before it starts (for the
//! algorithms with a managed Python environment): the interpreter with its
//! `venv`, and the GL/X libraries the pyorbslam3 wheel links. Checked first,
//! so a missing library is named with its Debian package instead of surfacing
//! as a failed install after the sequence was rendered.

use std::path::{Path, PathBuf};

/// The GL/X runtime libraries the pyorbslam3 wheel links but does not ship
/// (scripts/setup-demo installs them), with the Debian package of each.
pub const WHEEL_LIBRARIES: [(&str, &str); 7] = [
    ("libGL.so.1", "libgl1"),
    ("libEGL.so.1", "libegl1"),
    ("libOpenGL.so.0", "libopengl0"),
    ("libSM.so.6", "libsm6"),
    ("libICE.so.6", "libice6"),
    ("libX11.so.6", "libx11-6"),
    ("libXext.so.6", "libxext6"),
];

/// Where the prerequisite check looks: the `PATH` for the interpreter and the
/// library folders for the wheel's shared libraries. [`Probe::from_env`] is this
/// machine; tests pass their own (a PATH without python3, an empty library
/// folder through `EVALCTL_LIBRARY_DIRS`).
#[derive(Debug, Clone)]
pub struct Probe {
    pub path: std::ffi::OsString,
    pub lib_dirs: Vec<PathBuf>,
    /// The interpreter that creates the environments ([`crate::algos::base_python`]).
    pub python: String,
}

impl Probe {
    /// This process's `PATH`; the library folders of `EVALCTL_LIBRARY_DIRS`
    /// (colon separated) when set, else `LD_LIBRARY_PATH` and the dynamic
    /// loader's standard folders (Debian multiarch included).
    pub fn from_env() -> Probe {
        let split = |v: std::ffi::OsString| std::env::split_paths(&v).collect::<Vec<PathBuf>>();
        let lib_dirs = match std::env::var_os("EVALCTL_LIBRARY_DIRS") {
            Some(v) => split(v),
            None => {
                let mut d = std::env::var_os("LD_LIBRARY_PATH")
                    .map(split)
                    .unwrap_or_default();
                let arch = format!("{}-linux-gnu", std::env::consts::ARCH);
                for base in ["/lib", "/usr/lib", "/usr/local/lib"] {
                    d.push(Path::new(base).join(&arch));
                    d.push(PathBuf::from(base));
                }
                d.extend(["/lib64", "/usr/lib64"].map(PathBuf::from));
                d
            }
        };
        Probe {
            path: std::env::var_os("PATH").unwrap_or_default(),
            lib_dirs,
            python: crate::algos::base_python(),
        }
    }

    /// The interpreter's file: itself when it names a path, else the first
    /// executable of that name on `path`.
    fn find_python(&self) -> Option<PathBuf> {
        use std::os::unix::fs::PermissionsExt;
        let exe = |p: &Path| {
            p.metadata()
                .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        };
        if self.python.contains('/') {
            let p = PathBuf::from(&self.python);
            return exe(&p).then_some(p);
        }
        std::env::split_paths(&self.path)
            .map(|d| d.join(&self.python))
            .find(|p| exe(p))
    }
}

/// A prerequisite of the demo this machine lacks.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Missing {
    /// What is missing, for people.
    pub what: String,
    /// The Debian package that provides it.
    pub package: &'static str,
}

/// What `evalctl demo` needs before it starts (the algorithms with a managed
/// Python environment only): the interpreter, its `venv` + `ensurepip`
/// (python3-venv on Debian), and the wheel's GL/X runtime libraries.
pub fn check_prerequisites(probe: &Probe) -> Vec<Missing> {
    let mut missing = Vec::new();
    match probe.find_python() {
        None => missing.push(Missing {
            what: format!("{} (not on PATH)", probe.python),
            package: "python3",
        }),
        Some(py) => {
            let venv = std::process::Command::new(&py)
                .args(["-c", "import venv, ensurepip"])
                .env("PATH", &probe.path)
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .status()
                .is_ok_and(|s| s.success());
            if !venv {
                missing.push(Missing {
                    what: format!(
                        "the venv module of {} (import venv, ensurepip)",
                        py.display()
                    ),
                    package: "python3-venv",
                });
            }
        }
    }
    for (lib, package) in WHEEL_LIBRARIES {
        if !probe.lib_dirs.iter().any(|d| d.join(lib).exists()) {
            missing.push(Missing {
                what: format!("{lib} (the pyorbslam3 wheel links it)"),
                package,
            });
        }
    }
    missing
}

/// The error for missing prerequisites: each one with its package, and the
/// commands that install them.
pub fn prerequisites_error(missing: &[Missing]) -> String {
    let mut s = String::from("evalctl demo: this machine lacks what the demo needs:\n");
    for m in missing {
        s += &format!("  - {} — Debian package {}\n", m.what, m.package);
    }
    let mut packages: Vec<&str> = missing.iter().map(|m| m.package).collect();
    packages.dedup();
    s += &format!(
        "Install them with:\n  sudo apt-get install -y {}\n\
         or run `bash scripts/setup-demo` (installs only what the demo needs).",
        packages.join(" ")
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prerequisites_name_the_missing_package_and_the_command() {
        let tmp = tempfile::tempdir().expect("tempdir");
        // A PATH without python3 and an empty library folder: everything missing.
        let probe = Probe {
            path: tmp.path().as_os_str().to_owned(),
            lib_dirs: vec![tmp.path().to_path_buf()],
            python: "python3".into(),
        };
        let missing = check_prerequisites(&probe);
        let packages: Vec<&str> = missing.iter().map(|m| m.package).collect();
        assert_eq!(
            packages,
            vec![
                "python3",
                "libgl1",
                "libegl1",
                "libopengl0",
                "libsm6",
                "libice6",
                "libx11-6",
                "libxext6"
            ]
        );
        let e = prerequisites_error(&missing);
        assert!(
            e.contains("python3 (not on PATH) — Debian package python3"),
            "{e}"
        );
        assert!(
            e.contains("sudo apt-get install -y python3 libgl1 libegl1"),
            "{e}"
        );
        assert!(e.contains("bash scripts/setup-demo"), "{e}");
        // One library present (a file of that name), a python3 without venv.
        std::fs::write(tmp.path().join("libGL.so.1"), b"").expect("lib");
        let py = tmp.path().join("python3");
        std::fs::write(&py, "#!/bin/sh\nexit 1\n").expect("fake python");
        std::fs::set_permissions(&py, std::os::unix::fs::PermissionsExt::from_mode(0o755))
            .expect("chmod");
        let missing = check_prerequisites(&probe);
        assert_eq!(missing[0].package, "python3-venv", "{missing:?}");
        assert!(!missing.iter().any(|m| m.package == "libgl1"));
        assert_eq!(missing.len(), 7);
    }
}
