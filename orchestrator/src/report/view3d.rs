//! The interactive 3D trajectory view of a sequence page (three.js).
//!
//! three.js is vendored (`orchestrator/assets/three/`, version, sha256 and
//! licence in its `VERSION.md`) and inlined: each module becomes a
//! `data:text/javascript;base64,…` URL behind an import map (`three`,
//! `three/addons/OrbitControls.js`), so the page needs no network and no
//! server — Chromium refuses ES modules from `file://` but loads `data:` ones.
//! `three.module.min.js` imports `./three.core.min.js`; that one specifier is
//! renamed to the map's `three/core` (the core's `data:` URL) when the page is
//! written (the vendored files stay byte-identical to the npm tarball).
//!
//! What the view does (all in the page's script, `SCRIPT`): ground truth
//! and every trial of every algorithm (the palette of the 2D plots) as
//! lines with a dot per pose; orbit / zoom / pan (OrbitControls: left drag,
//! wheel, right drag); a legend to toggle an algorithm or a single trial (the
//! median-ATE trial of each algorithm is shown, the others are off until ticked)
//! and to colour the tracks by their per-pose ATE (colour bar with its range).
//!
//! The URL fragment sets the view (read on load and on every `hashchange`):
//! `az=<deg>` azimuth about +z from +x, `el=<deg>` elevation, `zoom=<f>` (1 =
//! everything fits), `hide=<algo>,<algo>` algorithms off, `trials=all` every
//! trial on, `gt=0` ground truth off, `color=ate` colour by ATE, `legend=0` no
//! legend, `full=1` the view fills the window. When the first frame is drawn the
//! view's element gets `data-state="drawn"` (and `data-state="error"` with the
//! message if WebGL or the script fails).

use std::fmt::Write as _;
use std::sync::OnceLock;

use base64::Engine as _;
use serde::Serialize;

use super::escape::html as esc;

const THREE_CORE: &str = include_str!("../../assets/three/three.core.min.js");
const THREE_MODULE: &str = include_str!("../../assets/three/three.module.min.js");
const ORBIT_CONTROLS: &str = include_str!("../../assets/three/OrbitControls.js");
/// The specifier by which `three.module.min.js` imports the core.
const CORE_SPECIFIER: &str = "\"./three.core.min.js\"";

/// One trajectory of the view.
#[derive(Debug, Clone, Serialize)]
pub struct Track3d {
    /// Legend group (the algorithm) and the entry within it.
    pub algorithm: String,
    pub trial: u32,
    pub run_key: String,
    /// ATE rmse of the trial (metres), if analysed.
    pub ate: Option<f64>,
    /// Shown when the page opens (the algorithm's median-ATE trial).
    pub shown: bool,
    /// `#rrggbb`.
    pub color: String,
    /// x, y, z of every pose, flat, in the ground truth's frame.
    pub p: Vec<f64>,
    /// Per-pose translation error (metres) against the matched ground truth;
    /// −1 for a pose without a match.
    pub e: Vec<f64>,
}

/// Everything the view draws.
#[derive(Debug, Clone, Serialize)]
pub struct View3d {
    pub title: String,
    /// Ground-truth positions, flat x, y, z.
    pub groundtruth: Vec<f64>,
    /// `#rrggbb` of the ground truth (the 2D figures' first colour).
    pub gt_color: String,
    pub tracks: Vec<Track3d>,
}

/// `#rrggbb` of a plot colour.
pub fn hex(c: plotters::style::RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// Positions rounded to 0.1 mm (the page carries thousands of poses).
pub fn flat(points: impl Iterator<Item = nalgebra::Vector3<f64>>) -> Vec<f64> {
    let r = |v: f64| (v * 1e4).round() / 1e4;
    points.flat_map(|p| [r(p.x), r(p.y), r(p.z)]).collect()
}

fn data_url(js: &str) -> String {
    format!(
        "data:text/javascript;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(js)
    )
}

/// The import map of the vendored modules (built once per process).
fn import_map() -> &'static str {
    static MAP: OnceLock<String> = OnceLock::new();
    MAP.get_or_init(|| {
        debug_assert!(THREE_MODULE.contains(CORE_SPECIFIER));
        // The core gets its own (bare) name in the map instead of being nested
        // in the module's data: URL, which would encode it twice.
        let module = data_url(&THREE_MODULE.replace(CORE_SPECIFIER, "\"three/core\""));
        serde_json::json!({
            "imports": {
                "three/core": data_url(THREE_CORE),
                "three": module,
                "three/addons/OrbitControls.js": data_url(ORBIT_CONTROLS),
            }
        })
        .to_string()
    })
}

/// JSON safe inside a `<script>` element (no `</script>`, no `<!--`).
fn script_json<T: Serialize>(v: &T) -> String {
    serde_json::to_string(v)
        .unwrap_or_else(|_| "null".into())
        .replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

const STYLE: &str = r#"
#view3d { position: relative; width: 100%; max-width: 1100px; height: 620px; border: 1px solid #ccc; background: #fff; }
#view3d.full { position: fixed; inset: 0; max-width: none; width: 100vw; height: 100vh; border: 0; z-index: 10; }
#view3d canvas { display: block; width: 100%; height: 100%; }
#view3d .legend { position: absolute; top: 8px; right: 8px; background: rgba(255,255,255,0.92); border: 1px solid #ccc;
  padding: 6px 9px; font-size: 12px; max-height: 90%; overflow: auto; text-align: left; }
#view3d .legend ul { list-style: none; margin: 0 0 0 1.4em; padding: 0; }
#view3d .legend .off { opacity: 0.35; }
#view3d .sw { display: inline-block; width: 14px; height: 4px; vertical-align: middle; margin-right: 4px; }
#view3d .bar { height: 8px; width: 160px; background: linear-gradient(to right, #440154, #3b528b, #21918c, #5ec962, #fde725); }
#view3d .msg { position: absolute; left: 8px; bottom: 6px; font-size: 12px; color: #555; }
"#;

/// The view's script (an ES module importing the vendored three.js).
const SCRIPT: &str = r#"
import * as THREE from "three";
import { OrbitControls } from "three/addons/OrbitControls.js";
const box = document.getElementById("view3d");
try {
  const data = JSON.parse(document.getElementById("view3d-data").textContent);
  const params = () => new URLSearchParams(location.hash.replace(/^#/, ""));
  if (params().get("full") === "1") { box.classList.add("full"); }
  const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setClearColor(0xffffff, 1);
  box.prepend(renderer.domElement);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(45, 1, 0.001, 1e6);
  camera.up.set(0, 0, 1);
  const controls = new OrbitControls(camera, renderer.domElement);
  // Bounds of everything, for the default view.
  const bb = new THREE.Box3();
  const grow = (p) => { for (let i = 0; i + 2 < p.length; i += 3) { bb.expandByPoint(new THREE.Vector3(p[i], p[i + 1], p[i + 2])); } };
  grow(data.groundtruth); data.tracks.forEach((t) => grow(t.p));
  if (bb.isEmpty()) { bb.expandByPoint(new THREE.Vector3(0, 0, 0)); }
  const centre = bb.getCenter(new THREE.Vector3());
  const radius = Math.max(bb.getSize(new THREE.Vector3()).length() / 2, 1e-3);
  // Viridis stops for the ATE colouring.
  const stops = [[0x44, 0x01, 0x54], [0x3b, 0x52, 0x8b], [0x21, 0x91, 0x8c], [0x5e, 0xc9, 0x62], [0xfd, 0xe7, 0x25]];
  const viridis = (u) => {
    u = Math.min(1, Math.max(0, u)) * (stops.length - 1);
    const i = Math.min(stops.length - 2, Math.floor(u)), f = u - i;
    return stops[i].map((c, k) => (c + f * (stops[i + 1][k] - c)) / 255);
  };
  function object(p, color) {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(p, 3));
    const group = new THREE.Group();
    const line = new THREE.Line(g, new THREE.LineBasicMaterial({ color }));
    const dots = new THREE.Points(g, new THREE.PointsMaterial({ color, size: 3, sizeAttenuation: false }));
    group.add(line, dots);
    group.userData = { g, line, dots, color };
    return group;
  }
  const gt = object(data.groundtruth, new THREE.Color(data.gt_color).getHex());
  scene.add(gt);
  const tracks = data.tracks.map((t) => {
    const o = object(t.p, new THREE.Color(t.color).getHex());
    o.userData.track = t;
    scene.add(o);
    return o;
  });
  const maxErr = Math.max(1e-9, ...data.tracks.flatMap((t) => t.e.filter((v) => v >= 0)));
  function colourBy(ate) {
    tracks.forEach((o) => {
      const { g, line, dots, track } = o.userData;
      if (ate && !g.getAttribute("color")) {
        const c = [];
        track.e.forEach((v) => { c.push(...(v < 0 ? [0.6, 0.6, 0.6] : viridis(v / maxErr))); });
        g.setAttribute("color", new THREE.Float32BufferAttribute(c, 3));
      }
      [line, dots].forEach((m) => {
        m.material.vertexColors = ate;
        m.material.color.set(ate ? 0xffffff : o.userData.color);
        m.material.needsUpdate = true;
      });
    });
  }
  // Legend: one entry per algorithm, one sub-entry per trial.
  const legend = document.createElement("div");
  legend.className = "legend";
  const algos = [...new Set(data.tracks.map((t) => t.algorithm))];
  const esc = (s) => String(s).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" }[c]));
  let html = '<label><input type="checkbox" data-gt checked> <span class="sw" style="background:' + esc(data.gt_color) + '"></span>ground truth</label><br>';
  algos.forEach((a, ai) => {
    const ts = data.tracks.map((t, i) => [t, i]).filter(([t]) => t.algorithm === a);
    html += '<div data-algo-entry="' + ai + '"><label><input type="checkbox" data-algo="' + ai + '"> <span class="sw" style="background:' + esc(ts[0][0].color) + '"></span>' + esc(a) + '</label><ul>';
    ts.forEach(([t, i]) => {
      const ate = t.ate == null ? "—" : (t.ate < 0.001 ? t.ate.toExponential(2) : t.ate.toFixed(4)) + " m";
      html += '<li><label><input type="checkbox" data-track="' + i + '"> trial ' + t.trial + ' · ATE ' + ate + (t.shown ? " (median)" : "") + '</label></li>';
    });
    html += "</ul></div>";
  });
  html += '<label><input type="checkbox" data-ate> colour by ATE</label><div data-bar hidden><div class="bar"></div>0 … ' + (maxErr < 0.001 ? maxErr.toExponential(2) : maxErr.toFixed(4)) + ' m</div>';
  legend.innerHTML = html;
  box.append(legend);
  const msg = document.createElement("div");
  msg.className = "msg";
  msg.textContent = "drag: orbit · wheel: zoom · right drag: pan · view: #az=…&el=…&zoom=…";
  box.append(msg);
  const on = new Set(data.tracks.map((t, i) => (t.shown ? i : -1)).filter((i) => i >= 0));
  let ate = false;
  function sync() {
    gt.visible = legend.querySelector("[data-gt]").checked;
    tracks.forEach((o, i) => { o.visible = on.has(i); });
    legend.querySelectorAll("[data-track]").forEach((b) => { b.checked = on.has(+b.dataset.track); });
    algos.forEach((a, ai) => {
      const idx = data.tracks.map((t, i) => (t.algorithm === a ? i : -1)).filter((i) => i >= 0);
      const any = idx.some((i) => on.has(i));
      legend.querySelector('[data-algo="' + ai + '"]').checked = any;
      legend.querySelector('[data-algo-entry="' + ai + '"]').classList.toggle("off", !any);
    });
    legend.querySelector("[data-ate]").checked = ate;
    legend.querySelector("[data-bar]").hidden = !ate;
    colourBy(ate);
    render();
  }
  legend.addEventListener("change", (ev) => {
    const b = ev.target;
    if (b.dataset.track !== undefined) { b.checked ? on.add(+b.dataset.track) : on.delete(+b.dataset.track); }
    if (b.dataset.algo !== undefined) {
      const a = algos[+b.dataset.algo];
      data.tracks.forEach((t, i) => {
        if (t.algorithm !== a) { return; }
        if (!b.checked) { on.delete(i); } else if (t.shown) { on.add(i); }
      });
    }
    if (b.dataset.ate !== undefined) { ate = b.checked; }
    sync();
  });
  function applyHash() {
    const q = params();
    box.classList.toggle("full", q.get("full") === "1");
    legend.hidden = q.get("legend") === "0";
    const num = (k, d) => { const v = parseFloat(q.get(k)); return Number.isFinite(v) ? v : d; };
    const az = num("az", -60) * Math.PI / 180, el = num("el", 30) * Math.PI / 180;
    const zoom = Math.max(1e-3, num("zoom", 1));
    const d = radius / Math.sin(camera.fov * Math.PI / 360) / zoom;
    camera.position.set(centre.x + d * Math.cos(el) * Math.cos(az), centre.y + d * Math.cos(el) * Math.sin(az), centre.z + d * Math.sin(el));
    controls.target.copy(centre);
    on.clear();
    const all = q.get("trials") === "all";
    const hide = new Set((q.get("hide") || "").split(",").filter((s) => s));
    data.tracks.forEach((t, i) => { if ((t.shown || all) && !hide.has(t.algorithm)) { on.add(i); } });
    legend.querySelector("[data-gt]").checked = q.get("gt") !== "0";
    ate = q.get("color") === "ate";
    resize();
    controls.update();
    sync();
  }
  function resize() {
    const w = Math.max(1, box.clientWidth), h = Math.max(1, box.clientHeight);
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.near = radius / 1000; camera.far = radius * 1000;
    camera.updateProjectionMatrix();
  }
  function render() { renderer.render(scene, camera); }
  controls.addEventListener("change", render);
  window.addEventListener("hashchange", applyHash);
  window.addEventListener("resize", () => { resize(); render(); });
  applyHash();
  box.dataset.state = "drawn";
} catch (e) {
  box.dataset.state = "error";
  box.dataset.error = String(e);
  box.textContent = "3D view unavailable: " + e;
}
"#;

/// The 3D view's HTML: style, import map, data, container and script. Put it
/// once per page (an import map must come before the page's module scripts).
pub fn render(view: &View3d) -> String {
    let mut o = String::new();
    let _ = write!(
        o,
        "<style>{STYLE}</style>\n<script type=\"importmap\">{}</script>\n\
         <script type=\"application/json\" id=\"view3d-data\">{}</script>\n\
         <div id=\"view3d\" data-state=\"loading\" aria-label=\"{}\"></div>\n\
         <script type=\"module\">{SCRIPT}</script>\n",
        import_map(),
        script_json(view),
        esc(&view.title),
    );
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use sha2::{Digest, Sha256};

    /// The vendored files are the ones VERSION.md names (byte-identical to the
    /// npm tarball of the pinned version).
    #[test]
    fn vendored_three_matches_its_recorded_sha256() {
        let notes = include_str!("../../assets/three/VERSION.md");
        for (name, text) in [
            ("three.core.min.js", THREE_CORE),
            ("three.module.min.js", THREE_MODULE),
            ("OrbitControls.js", ORBIT_CONTROLS),
        ] {
            let sum = hex::encode(Sha256::digest(text.as_bytes()));
            let row = notes
                .lines()
                .find(|l| l.starts_with(&format!("| `{name}`")))
                .unwrap_or_else(|| panic!("VERSION.md lists {name}"));
            assert!(row.contains(&sum), "{name}: sha256 {sum} not in {row:?}");
        }
        assert!(THREE_MODULE.contains(CORE_SPECIFIER));
        assert!(ORBIT_CONTROLS.contains("from 'three'"));
    }

    #[test]
    fn hostile_names_cannot_end_the_data_script() {
        let view = View3d {
            title: "</script><b>".into(),
            groundtruth: vec![0.0, 0.0, 0.0],
            gt_color: "#000000".into(),
            tracks: vec![Track3d {
                algorithm: "</script><script>alert(1)</script>".into(),
                trial: 0,
                run_key: "k".into(),
                ate: Some(0.1),
                shown: true,
                color: "#000000".into(),
                p: vec![1.0, 2.0, 3.0],
                e: vec![0.1],
            }],
        };
        let html = render(&view);
        assert_eq!(html.matches("</script>").count(), 3, "only our own three");
        assert!(html.contains("\\u003c/script\\u003e\\u003cscript\\u003ealert(1)"));
    }
}
