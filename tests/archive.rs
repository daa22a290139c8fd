//! Hostile archives against the extractor: links that
//! escape only once earlier members' links are followed, folders replaced by
//! links, members written through links, hard links through links — each in a
//! tar, a tar.gz, a zip and a zip inside a zip, and once end to end through
//! `evalctl fetch` from a loopback server.
//!
//! Every case runs in a fresh temporary folder `T` holding `canary/` (one file,
//! `canary/f`) beside the data root `data/`; the archive's links are aimed at
//! `T/canary`. A refused case must leave `canary/` as it was, no target, no
//! staging folder and nothing else in `T`.

use crate::support::archives::{dir, file, hard, sym, tar_gz_of, tar_of, zip_of, Member};
use crate::support::bin::{evalctl, text};
use crate::support::files::walk;
use crate::support::http_server;

use std::path::PathBuf;

use evalctl::archive::{extract, ArchiveError, Limits, Stats};
use http_server::{Resource, Server};

/// `n` times `../`.
fn ups(n: usize) -> String {
    "../".repeat(n)
}

/// A zip holding `inner/h.zip` (the zip of `members`) and one harmless file.
fn zip_in_zip(members: &[Member]) -> Vec<u8> {
    let inner = zip_of(members);
    zip_of(&[
        file("README.txt", "outer"),
        Member::File("inner/h.zip".to_string(), inner),
    ])
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Tar,
    TarGz,
    Zip,
    ZipInZip,
}

const ALL: [Kind; 4] = [Kind::Tar, Kind::TarGz, Kind::Zip, Kind::ZipInZip];

impl Kind {
    fn file_name(self) -> &'static str {
        match self {
            Kind::Tar => "h.tar",
            Kind::TarGz => "h.tar.gz",
            Kind::Zip => "h.zip",
            Kind::ZipInZip => "outer.zip",
        }
    }
    fn bytes(self, members: &[Member]) -> Vec<u8> {
        match self {
            Kind::Tar => tar_of(members),
            Kind::TarGz => tar_gz_of(members),
            Kind::Zip => zip_of(members),
            Kind::ZipInZip => zip_in_zip(members),
        }
    }
    /// `..` steps from the folder the members land in up to `T`: the staging root is
    /// `T/data/ds/.extract-*`, and an inner zip lands one folder deeper, in `inner/`.
    fn depth(self) -> usize {
        match self {
            Kind::ZipInZip => 4,
            _ => 3,
        }
    }
}

/// The temporary folder `T` of one case.
struct Case {
    t: tempfile::TempDir,
}

impl Case {
    fn new() -> Self {
        let t = tempfile::tempdir().expect("tempdir");
        std::fs::create_dir_all(t.path().join("canary")).expect("canary");
        std::fs::write(t.path().join("canary/f"), b"secret").expect("canary/f");
        std::fs::create_dir_all(t.path().join("data/ds")).expect("data root");
        std::fs::create_dir_all(t.path().join("in")).expect("in");
        Self { t }
    }
    fn target(&self) -> PathBuf {
        self.t.path().join("data/ds/target")
    }
    fn run(&self, kind: Kind, members: &[Member]) -> Result<Stats, ArchiveError> {
        let a = self.t.path().join("in").join(kind.file_name());
        std::fs::write(&a, kind.bytes(members)).expect("write archive");
        extract(&a, &self.target(), &[], &Limits::default())
    }
    /// `T` holds exactly the canary (unchanged), the archive and an empty `data/ds`.
    fn assert_untouched(&self, what: &str) {
        let mut all: Vec<String> = walk(self.t.path())
            .iter()
            .map(|p| {
                p.strip_prefix(self.t.path())
                    .expect("prefix")
                    .display()
                    .to_string()
            })
            .collect();
        all.sort();
        let archives: Vec<String> = std::fs::read_dir(self.t.path().join("in"))
            .expect("ls in")
            .flatten()
            .map(|e| format!("in/{}", e.file_name().to_string_lossy()))
            .collect();
        let mut want: Vec<String> = ["canary", "canary/f", "data", "data/ds", "in"]
            .iter()
            .map(|s| s.to_string())
            .chain(archives)
            .collect();
        want.sort();
        assert_eq!(all, want, "{what}: left behind or written outside");
        assert_eq!(
            std::fs::read(self.t.path().join("canary/f")).expect("canary/f"),
            b"secret",
            "{what}: canary changed"
        );
        let meta = std::fs::symlink_metadata(self.t.path().join("canary")).expect("canary");
        assert!(meta.is_dir(), "{what}: canary replaced");
    }
}

/// The refusal's message; anything else (success, an I/O error) fails the test.
fn refused(r: Result<Stats, ArchiveError>, what: &str) -> String {
    match r {
        Err(e @ ArchiveError::Refused { .. }) => e.to_string(),
        other => panic!("{what}: expected a refusal, got {other:?}"),
    }
}

/// Run `members(depth)` in every kind of archive; each must be refused with a message
/// containing one of `words`, and leave `T` untouched.
fn refused_everywhere(
    name: &str,
    kinds: &[Kind],
    members: impl Fn(usize) -> Vec<Member>,
    words: &[&str],
) {
    for &kind in kinds {
        let c = Case::new();
        let what = format!("{name} in {kind:?}");
        let msg = refused(c.run(kind, &members(kind.depth())), &what);
        assert!(
            words.iter().any(|w| msg.contains(w)),
            "{what}: unclear message: {msg}"
        );
        c.assert_untouched(&what);
    }
}

/// `c1/c2/c3/c4/up -> ../../../..`: a link that itself stays inside (it is the root).
fn up_link() -> Vec<Member> {
    vec![dir("c1/c2/c3/c4/"), sym("c1/c2/c3/c4/up", "../../../..")]
}

/// A folder `x` replaced by a link through `up`, then `x/PWNED`: an extractor that
/// remembers folders between members writes `T/canary/PWNED`.
fn write_through_replaced_folder(d: usize) -> Vec<Member> {
    let mut m = up_link();
    m.extend([
        dir("x/"),
        sym("x", &format!("c1/c2/c3/c4/up/{}canary", ups(d))),
        file("x/PWNED", "pwned"),
    ]);
    m
}

#[test]
fn a_folder_replaced_by_an_escaping_link_is_refused_and_nothing_written_through_it() {
    refused_everywhere(
        "write through a replaced folder",
        &ALL,
        write_through_replaced_folder,
        &["outside"],
    );
}

#[test]
fn a_link_resolving_outside_after_an_earlier_link_is_refused() {
    // `rgb/PWNED -> ../c1/c2/c3/c4/up/../../../canary` passes a
    // textual check (it never climbs above `rgb/..`) but the kernel follows `up` first.
    refused_everywhere(
        "rgb/PWNED through up",
        &ALL,
        |d| {
            let mut m = up_link();
            m.extend([
                dir("rgb/"),
                file("rgb/1.png", "p"),
                sym("rgb/PWNED", &format!("../c1/c2/c3/c4/up/{}canary", ups(d))),
            ]);
            m
        },
        &["outside"],
    );
}

#[test]
fn a_chain_of_links_is_resolved_link_by_link() {
    // up -> root, up2 -> up (a link to a link), esc -> up2/../../../canary.
    refused_everywhere(
        "link-to-link chain",
        &ALL,
        |d| {
            let deep = "q1/q2/q3/q4/q5/q6";
            vec![
                dir(&format!("{deep}/")),
                sym(&format!("{deep}/up"), &ups(6)),
                sym(&format!("{deep}/up2"), "up"),
                sym(&format!("{deep}/esc"), &format!("up2/{}canary", ups(d))),
            ]
        },
        &["outside"],
    );
}

#[test]
fn a_member_through_a_link_created_two_entries_earlier_is_refused() {
    // Between the link replacing `x` and the member `x/PWNED` sits another entry.
    refused_everywhere(
        "member two entries after the link",
        &ALL,
        |d| {
            let mut m = up_link();
            m.extend([
                dir("x/"),
                file("x/a.txt", "a"),
                sym("x", &format!("c1/c2/c3/c4/up/{}canary", ups(d))),
                file("other.txt", "o"),
                file("x/PWNED", "pwned"),
            ]);
            m
        },
        &["outside", "replace"],
    );
    // The same with a link that stays inside: a replaced folder is refused as such
    // (before the fix `x/PWNED` went through the link into `y/`).
    refused_everywhere(
        "folder replaced by an inner link",
        &ALL,
        |_| {
            vec![
                dir("y/"),
                dir("x/"),
                file("x/a.txt", "a"),
                sym("x", "y"),
                file("other.txt", "o"),
                file("x/PWNED", "pwned"),
            ]
        },
        &["would replace the folder", "a link may not replace it"],
    );
}

#[test]
fn a_link_replaced_by_a_folder_is_refused() {
    refused_everywhere(
        "link replaced by a folder",
        &ALL,
        |d| {
            let mut m = up_link();
            m.extend([
                dir("y/"),
                sym("x", "y"),
                dir("x/"),
                file("x/PWNED", "pwned"),
                // Had `x` become a folder, a later link could not change it again.
                sym("z", &format!("x/{}canary", ups(d))),
            ]);
            m
        },
        &["not a folder"],
    );
}

#[test]
fn a_link_whose_meaning_a_later_member_would_choose_is_refused() {
    // `l -> p/..` is the root while `p` does not exist; a later `p -> .` would make it
    // the root's parent. `..` after a name the archive has not defined yet is refused.
    refused_everywhere(
        "late definition",
        &ALL,
        |_| vec![sym("l", "p/.."), sym("p", ".")],
        &["not a folder of the archive"],
    );
}

#[test]
fn hard_links_through_links_are_refused() {
    let kinds = [Kind::Tar, Kind::TarGz];
    // `..` after a link in a hard-link target.
    refused_everywhere(
        "hard link with .. after a link",
        &kinds,
        |d| {
            let mut m = up_link();
            m.push(hard("h", &format!("c1/c2/c3/c4/up/{}canary/f", ups(d))));
            m
        },
        &["hard link"],
    );
    // A hard link to a file extracted under `x/` after `x` became a link to the canary:
    // before the fix `h` was a second name of `T/canary/f`, installed inside the target.
    refused_everywhere(
        "hard link through a replaced folder",
        &kinds,
        |d| {
            let mut m = up_link();
            m.extend([
                dir("x/"),
                file("x/f", "inside"),
                sym("x", &format!("c1/c2/c3/c4/up/{}canary", ups(d))),
                hard("h", "x/f"),
            ]);
            m
        },
        &["outside", "hard link"],
    );
    // A hard link whose target's folder is a link (inside) is refused too.
    refused_everywhere(
        "hard link through an inner link",
        &kinds,
        |_| vec![dir("y/"), file("y/f", "f"), sym("l", "y"), hard("h", "l/f")],
        &["hard link"],
    );
}

#[test]
fn links_that_stay_inside_still_work() {
    for kind in ALL {
        let c = Case::new();
        let members = vec![
            dir("seq/rgb/"),
            file("seq/rgb/1.png", "p"),
            sym("seq/latest", "rgb/1.png"),
            // A link to a link, and `..` after a real folder and after a link to one.
            sym("seq/img", "latest"),
            sym("seq/back", "rgb/../rgb/1.png"),
            sym("seq/r", "rgb"),
            sym("seq/back2", "r/../rgb/1.png"),
            sym("top", "seq/r/../../seq/rgb"),
            // Not there yet, names only: fine (dangling, or filled in later).
            sym("seq/later", "depth/1.png"),
            dir("seq/depth/"),
            file("seq/depth/1.png", "d"),
            file("seq/notes.txt", "new"),
        ];
        c.run(kind, &members)
            .unwrap_or_else(|e| panic!("{kind:?}: {e}"));
        let base = match kind {
            Kind::ZipInZip => c.target().join("inner"),
            _ => c.target(),
        };
        for (l, want) in [
            ("seq/latest", "p"),
            ("seq/img", "p"),
            ("seq/back", "p"),
            ("seq/back2", "p"),
            ("top/1.png", "p"),
            ("seq/later", "d"),
            ("seq/notes.txt", "new"),
        ] {
            assert_eq!(
                std::fs::read_to_string(base.join(l)).unwrap_or_else(|e| panic!("{l}: {e}")),
                want,
                "{kind:?} {l}"
            );
        }
        if kind == Kind::ZipInZip {
            assert!(!base.join("h.zip").exists(), "inner zip removed");
        }
    }
    // A hard link to an earlier file, and an earlier file replaced by a newer one (tar).
    let c = Case::new();
    c.run(
        Kind::Tar,
        &[
            dir("a/"),
            file("a/f", "x"),
            hard("b", "a/f"),
            hard("a/g", "a/f"),
            file("n.txt", "old"),
            file("n.txt", "new"),
        ],
    )
    .expect("hard links inside");
    assert_eq!(std::fs::read(c.target().join("n.txt")).expect("n"), b"new");
    assert_eq!(std::fs::read(c.target().join("b")).expect("b"), b"x");
    assert_eq!(std::fs::read(c.target().join("a/g")).expect("a/g"), b"x");
}

#[test]
fn link_loops_are_harmless() {
    // `a -> b`, `b -> a`: dangling for the kernel (ELOOP), nothing escapes.
    let c = Case::new();
    c.run(Kind::Tar, &[sym("a", "b"), sym("b", "a")])
        .expect("loops extract");
    assert!(std::fs::metadata(c.target().join("a")).is_err());
    // A link through the loop cannot be resolved: refused.
    let c = Case::new();
    let msg = refused(
        c.run(Kind::Tar, &[sym("a", "b"), sym("b", "a"), sym("c", "a/x")]),
        "through a loop",
    );
    assert!(msg.contains("too many levels"), "{msg}");
    c.assert_untouched("through a loop");
    // A chain longer than the kernel's 40 hops is refused when it is checked.
    let c = Case::new();
    let mut m = vec![dir("d/")];
    m.push(sym("l0", "d"));
    for i in 1..=41 {
        m.push(sym(&format!("l{i}"), &format!("l{}", i - 1)));
    }
    m.push(sym("z", "l41/.."));
    let msg = refused(c.run(Kind::Tar, &m), "41 hops");
    assert!(msg.contains("too many levels"), "{msg}");
    c.assert_untouched("41 hops");
}

// ---------------------------------------------------------------------------
// End to end: `evalctl fetch` of a hostile .tgz from a loopback server.

#[test]
fn evalctl_fetch_refuses_a_hostile_tgz_and_installs_nothing() {
    let t = tempfile::tempdir().expect("tempdir");
    let canary = t.path().join("canary");
    std::fs::create_dir_all(&canary).expect("canary");
    std::fs::write(canary.join("f"), b"secret").expect("canary/f");
    let data = t.path().join("data");
    // The staging root during `fetch` is data/<dataset>/.staging-*/raw/.extract-*: five
    // steps below T. Both archives above, the first one also in a nested case.
    let archives = [
        (
            "write-through",
            tar_gz_of(&write_through_replaced_folder(5)),
        ),
        ("rgb-link", {
            let mut m = up_link();
            m.extend([
                dir("rgbd_dataset_x/rgb/"),
                sym(
                    "rgbd_dataset_x/rgb/PWNED",
                    &format!("../../c1/c2/c3/c4/up/{}canary", ups(5)),
                ),
            ]);
            tar_gz_of(&m)
        }),
    ];
    let server = Server::start();
    for (i, (name, bytes)) in archives.iter().enumerate() {
        let path = format!("/hostile/{name}.tgz");
        server.put(&path, Resource::bytes(bytes.clone()));
        let manifest = t.path().join(format!("datasets-{i}.yaml"));
        std::fs::write(
            &manifest,
            format!(
                "datasets:\n  evil:\n    kind: tum\n    cameras:\n      c: {{fx: 1, fy: 1, cx: 1, cy: 1, fps: 30, depth_factor: 5000}}\n    sequences:\n      - name: s{i}\n        camera: c\n        urls: [\"{}\"]\n",
                server.url(&path)
            ),
        )
        .expect("manifest");
        let out = evalctl()
            .args([
                "fetch",
                "--dataset",
                "evil",
                "--quiet",
                "--backoff-ms",
                "10",
            ])
            .arg("--manifest")
            .arg(&manifest)
            .arg("--data-root")
            .arg(&data)
            .output()
            .expect("run evalctl");
        let text = format!("{name}: {}", text(&out));
        assert!(!out.status.success(), "{text}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("refused") && err.contains("outside"), "{text}");
        // Nothing beside the canary's own file, nothing installed, no staging left.
        let in_canary: Vec<_> = std::fs::read_dir(&canary).expect("ls").flatten().collect();
        assert_eq!(in_canary.len(), 1, "{text}");
        assert_eq!(std::fs::read(canary.join("f")).expect("f"), b"secret");
        let mut names: Vec<String> = std::fs::read_dir(data.join("evil"))
            .expect("ls evil")
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, vec![".downloads".to_string()], "{text}");
        let mut top: Vec<String> = std::fs::read_dir(t.path())
            .expect("ls T")
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| !n.starts_with("datasets"))
            .collect();
        top.sort();
        assert_eq!(top, vec!["canary", "data"], "{text}");
    }
}
