//! The Dockerfile include preprocessor: a line `# evalctl-include: <file>`
//! is replaced by that fragment of `dockerfiles/fragments/` (recursively,
//! cycles refused), each between `# ---- begin/end fragment` comment lines.
//! The directive is a comment to Docker, so an unexpanded Dockerfile still
//! parses; shared parts (the apply-patches step, common tools) are written
//! once.

use std::path::{Path, PathBuf};

use super::context_error::{io_err, ContextError};

/// Name of the folder under `dockerfiles/` holding shared fragments.
pub const FRAGMENTS_DIR: &str = "fragments";
/// The include directive recognised in Dockerfiles and fragments.
pub const INCLUDE_DIRECTIVE: &str = "# evalctl-include:";

/// Expand `# evalctl-include: <fragment>` lines of `dockerfile` with files
/// from `dockerfiles/fragments/`.
/// `dockerfiles` are the folders fragments are looked up in, in order (a
/// workspace's `dockerfiles/`, then the built-in one).
pub fn expand_dockerfile(
    dockerfiles: &[PathBuf],
    dockerfile: &Path,
) -> Result<String, ContextError> {
    let mut stack = Vec::new();
    expand_inner(dockerfiles, dockerfile, &mut stack)
}

fn expand_inner(
    dockerfiles: &[PathBuf],
    file: &Path,
    stack: &mut Vec<PathBuf>,
) -> Result<String, ContextError> {
    let text = std::fs::read_to_string(file).map_err(io_err(file))?;
    let mut out = String::with_capacity(text.len());
    stack.push(file.to_path_buf());
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        if let Some(rest) = t.strip_prefix(INCLUDE_DIRECTIVE) {
            let frag = rest.trim();
            let bad = |message: String| ContextError::Dockerfile {
                path: file.to_path_buf(),
                line: i + 1,
                message,
            };
            if frag.is_empty() || frag.contains('/') || frag.starts_with('.') {
                return Err(bad(format!(
                    "include {frag:?}: name a file in dockerfiles/{FRAGMENTS_DIR}/"
                )));
            }
            let candidates = dockerfiles.iter().map(|d| d.join(FRAGMENTS_DIR).join(frag));
            let p = candidates
                .clone()
                .find(|p| p.is_file())
                .or_else(|| candidates.clone().next())
                .unwrap_or_else(|| PathBuf::from(FRAGMENTS_DIR).join(frag));
            if !p.is_file() {
                return Err(bad(format!("no fragment {}", p.display())));
            }
            if stack.contains(&p) {
                return Err(bad(format!("fragment {frag} includes itself")));
            }
            out.push_str(&format!("# ---- begin fragment {frag}\n"));
            out.push_str(&expand_inner(dockerfiles, &p, stack)?);
            out.push_str(&format!("# ---- end fragment {frag}\n"));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    stack.pop();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fragments_nest_and_the_first_folder_that_has_one_wins() {
        let d = tempfile::tempdir().expect("tempdir");
        let (own, builtin) = (d.path().join("own"), d.path().join("builtin"));
        for dir in [&own, &builtin] {
            std::fs::create_dir_all(dir.join(FRAGMENTS_DIR)).expect("mkdir");
        }
        std::fs::write(own.join("fragments/a"), "RUN own a\n# evalctl-include: b\n").expect("a");
        std::fs::write(builtin.join("fragments/a"), "RUN builtin a\n").expect("a");
        std::fs::write(builtin.join("fragments/b"), "RUN builtin b\n").expect("b");
        let df = own.join("Dockerfile");
        std::fs::write(&df, "FROM x\n  # evalctl-include: a\nCMD y").expect("df");
        let text = expand_dockerfile(&[own.clone(), builtin.clone()], &df).expect("expand");
        assert_eq!(
            text,
            "FROM x\n# ---- begin fragment a\nRUN own a\n# ---- begin fragment b\n\
             RUN builtin b\n# ---- end fragment b\n# ---- end fragment a\nCMD y\n"
        );
        std::fs::write(&df, "# evalctl-include: ../a\n").expect("df");
        let e = expand_dockerfile(&[own], &df).expect_err("a path");
        assert!(e.to_string().contains("Dockerfile:1: include"), "{e}");
    }
}
