//! Where each drill-down page lives, relative to the report folder: the
//! writers link to these paths, the pages are written there.

use crate::report::escape::slug;

/// The run page of `run_key`, relative to the report folder.
pub fn run_page(run_key: &str) -> String {
    format!("runs/{}.html", slug(run_key))
}

/// The sequence page of `dataset`/`sequence`, relative to the report folder.
pub fn sequence_page(dataset: &str, sequence: &str) -> String {
    format!("sequences/{}.html", slug(&format!("{dataset}--{sequence}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn page_paths_are_file_safe() {
        assert_eq!(run_page("ab12/../x"), "runs/ab12____x.html");
        assert_eq!(
            sequence_page("tum_rgbd", "fr1 xyz"),
            "sequences/tum_rgbd--fr1_xyz.html"
        );
    }
}
