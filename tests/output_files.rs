//! Output files (SPEC §8): the ParaView series, the crack picture and the curve figures are
//! written for a small hand-built model, parsed back with a strict little XML reader and checked
//! against the model: counts, array lengths, round-tripped values, positions.

use rcdem::interaction::{particle_particle::DiscPair, point_contact, Interaction, Kind};
use rcdem::law::{Elastic, Law, MohrCoulomb, Softening};
use rcdem::model::{Body, BodyKind, Model};
use rcdem::output::{cracks, curve, svg, vtk};
use rcdem::record::StepRecord;
use std::path::{Path, PathBuf};

// ---------------------------------------------------------------------------------------------
// A strict minimal XML reader: elements, attributes, text, comments, the XML declaration.

#[derive(Debug, Clone, Default)]
struct Element {
    name: String,
    attrs: Vec<(String, String)>,
    children: Vec<Element>,
    text: String,
}

impl Element {
    fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// All descendants (and self) named `name`, in document order.
    fn all<'a>(&'a self, name: &str, out: &mut Vec<&'a Element>) {
        if self.name == name {
            out.push(self);
        }
        for c in &self.children {
            c.all(name, out);
        }
    }

    fn find_all(&self, name: &str) -> Vec<&Element> {
        let mut v = Vec::new();
        self.all(name, &mut v);
        v
    }

    /// The descendant with attribute `id`.
    fn by_id(&self, id: &str) -> Option<&Element> {
        if self.attr("id") == Some(id) {
            return Some(self);
        }
        self.children.iter().find_map(|c| c.by_id(id))
    }

    /// Text of this element and all descendants.
    fn all_text(&self) -> String {
        let mut s = self.text.clone();
        for c in &self.children {
            s.push_str(&c.all_text());
        }
        s
    }
}

struct Reader<'a> {
    s: &'a [u8],
    pos: usize,
}

fn is_name_char(c: u8) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, b'_' | b'-' | b':' | b'.')
}

impl<'a> Reader<'a> {
    fn err<T>(&self, what: &str) -> Result<T, String> {
        Err(format!("XML error at byte {}: {what}", self.pos))
    }

    fn starts(&self, p: &str) -> bool {
        self.s[self.pos..].starts_with(p.as_bytes())
    }

    fn skip_ws(&mut self) {
        while self.pos < self.s.len() && self.s[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
    }

    fn skip_past(&mut self, end: &str) -> Result<(), String> {
        match self.s[self.pos..]
            .windows(end.len())
            .position(|w| w == end.as_bytes())
        {
            Some(k) => {
                self.pos += k + end.len();
                Ok(())
            }
            None => self.err(&format!("unterminated, expected {end}")),
        }
    }

    /// Skip whitespace, comments and processing instructions.
    fn skip_misc(&mut self) -> Result<(), String> {
        loop {
            self.skip_ws();
            if self.starts("<!--") {
                let start = self.pos;
                self.skip_past("-->")?;
                let body = &self.s[start + 4..self.pos - 3];
                if body.windows(2).any(|w| w == b"--") {
                    return self.err("'--' inside a comment");
                }
            } else if self.starts("<?") {
                self.skip_past("?>")?;
            } else {
                return Ok(());
            }
        }
    }

    fn name(&mut self) -> Result<String, String> {
        let start = self.pos;
        while self.pos < self.s.len() && is_name_char(self.s[self.pos]) {
            self.pos += 1;
        }
        if start == self.pos {
            return self.err("expected a name");
        }
        Ok(String::from_utf8_lossy(&self.s[start..self.pos]).into_owned())
    }

    /// Check entities and the absence of `<` in character data; return it unescaped.
    fn chars(&self, raw: &[u8]) -> Result<String, String> {
        let t = std::str::from_utf8(raw).map_err(|e| format!("invalid UTF-8: {e}"))?;
        let mut out = String::new();
        let mut rest = t;
        while let Some(k) = rest.find('&') {
            out.push_str(&rest[..k]);
            let semi = rest[k..].find(';').ok_or("unterminated entity")?;
            let ent = &rest[k + 1..k + semi];
            out.push_str(match ent {
                "amp" => "&",
                "lt" => "<",
                "gt" => ">",
                "quot" => "\"",
                "apos" => "'",
                _ if ent.starts_with('#') => "?",
                _ => return Err(format!("unknown entity &{ent};")),
            });
            rest = &rest[k + semi + 1..];
        }
        out.push_str(rest);
        if out.contains('<') && !t.contains("&lt;") {
            return Err("'<' in character data".into());
        }
        Ok(out)
    }

    fn element(&mut self) -> Result<Element, String> {
        if !self.starts("<") {
            return self.err("expected '<'");
        }
        self.pos += 1;
        let mut e = Element {
            name: self.name()?,
            ..Default::default()
        };
        loop {
            self.skip_ws();
            if self.starts("/>") {
                self.pos += 2;
                return Ok(e);
            }
            if self.starts(">") {
                self.pos += 1;
                break;
            }
            let k = self.name()?;
            self.skip_ws();
            if !self.starts("=") {
                return self.err("expected '='");
            }
            self.pos += 1;
            self.skip_ws();
            let q = *self.s.get(self.pos).ok_or("end of input in a tag")?;
            if q != b'"' && q != b'\'' {
                return self.err("unquoted attribute value");
            }
            self.pos += 1;
            let start = self.pos;
            while self.pos < self.s.len() && self.s[self.pos] != q {
                if self.s[self.pos] == b'<' {
                    return self.err("'<' in an attribute value");
                }
                self.pos += 1;
            }
            if self.pos >= self.s.len() {
                return self.err("unterminated attribute value");
            }
            let v = self.chars(&self.s[start..self.pos])?;
            self.pos += 1;
            if e.attrs.iter().any(|(a, _)| *a == k) {
                return self.err(&format!("duplicate attribute {k}"));
            }
            e.attrs.push((k, v));
        }
        loop {
            let start = self.pos;
            while self.pos < self.s.len() && self.s[self.pos] != b'<' {
                self.pos += 1;
            }
            let text = self.chars(&self.s[start..self.pos])?;
            e.text.push_str(&text);
            if self.pos >= self.s.len() {
                return self.err(&format!("unclosed element <{}>", e.name));
            }
            if self.starts("</") {
                self.pos += 2;
                let n = self.name()?;
                if n != e.name {
                    return self.err(&format!("</{n}> closes <{}>", e.name));
                }
                self.skip_ws();
                if !self.starts(">") {
                    return self.err("expected '>'");
                }
                self.pos += 1;
                return Ok(e);
            }
            if self.starts("<!--") || self.starts("<?") {
                self.skip_misc()?;
                continue;
            }
            let child = self.element()?;
            e.children.push(child);
        }
    }
}

/// Parse a whole document: optional declaration and comments, one root element, nothing else.
fn parse_xml(text: &str) -> Result<Element, String> {
    let mut r = Reader {
        s: text.as_bytes(),
        pos: 0,
    };
    r.skip_misc()?;
    let root = r.element()?;
    r.skip_misc()?;
    if r.pos != r.s.len() {
        return r.err("content after the root element");
    }
    Ok(root)
}

fn read_xml(path: &Path) -> Element {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    parse_xml(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn the_xml_reader_rejects_malformed_documents() {
    assert!(parse_xml("<a><b/></a>").is_ok());
    assert!(parse_xml("<?xml version=\"1.0\"?>\n<!-- c -->\n<a x='1'>t &amp; u</a>\n").is_ok());
    for bad in [
        "<a><b></a>",
        "<a>",
        "<a x=1/>",
        "<a x=\"1\" x=\"2\"/>",
        "<a>&nbsp;</a>",
        "<a>x & y</a>",
        "<a/><b/>",
        "<a x=\"<\"/>",
        "<a><!-- a -- b --></a>",
    ] {
        assert!(parse_xml(bad).is_err(), "accepted {bad}");
    }
}

// ---------------------------------------------------------------------------------------------
// The model: 3 × 2 particles, a bar of two segments, a support and a loading plate.

const R: f64 = 2.0;
const PITCH: f64 = 4.2;

fn softening_law() -> Law {
    let s = Softening {
        s0: 1000.0,
        g: 10.0,
    };
    Law::MohrCoulomb(MohrCoulomb {
        kn: 1e6,
        ks: 4e5,
        tension: s,
        shear: s,
        mu: 0.5,
    })
}

fn elastic() -> Law {
    Law::Elastic(Elastic { k: [1e5, 4e4, 0.0] })
}

/// Bodies: particles 0..6 (row y = 0: 0, 1, 2; row y = PITCH: 3, 4, 5; even ids aggregates,
/// particle 4 has radius 1.5), segments 6, 7 at y = PITCH/2, plates 8 (support, bottom) and 9
/// (load, top). Interactions: 7 particle contacts, 1 joint, 2 interfaces, 2 ties.
fn tiny_model() -> Model {
    let mut bodies = Vec::new();
    for row in 0..2 {
        for col in 0..3 {
            let id = bodies.len();
            let kind = if id % 2 == 0 {
                BodyKind::Aggregate
            } else {
                BodyKind::Filler
            };
            let size = if id == 4 { 1.5 } else { R };
            bodies.push(Body {
                kind,
                x: [col as f64 * PITCH, row as f64 * PITCH],
                size,
                axis: [1.0, 0.0],
            });
        }
    }
    for k in 0..2 {
        let x = [(k as f64 + 0.5) * PITCH, 0.5 * PITCH];
        bodies.push(Body {
            kind: BodyKind::BarSegment,
            x,
            size: 0.5 * PITCH,
            axis: [1.0, 0.0],
        });
    }
    bodies.push(Body {
        kind: BodyKind::Plate,
        x: [PITCH, -R],
        size: 1.5 * PITCH,
        axis: [1.0, 0.0],
    });
    bodies.push(Body {
        kind: BodyKind::Plate,
        x: [PITCH, PITCH + R],
        size: 0.5 * PITCH,
        axis: [1.0, 0.0],
    });

    let pair = |a: usize, b: usize| {
        let (p, q) = (&bodies[a], &bodies[b]);
        DiscPair::new(p.x, p.size, q.x, q.size).kinematics()
    };
    let mut inter = Vec::new();
    for (a, b) in [(0, 1), (1, 2), (3, 4), (4, 5), (0, 3), (1, 4), (2, 5)] {
        inter.push(Interaction::new(
            Kind::ParticleParticle,
            a,
            b,
            pair(a, b),
            softening_law(),
        ));
    }
    inter.push(Interaction::new(Kind::BarBar, 6, 7, pair(6, 7), elastic()));
    inter.push(Interaction::new(
        Kind::BarParticle,
        6,
        1,
        pair(6, 1),
        elastic(),
    ));
    inter.push(Interaction::new(
        Kind::BarParticle,
        7,
        4,
        pair(7, 4),
        elastic(),
    ));
    let tie = |pl: usize, q: usize, n: [f64; 2]| {
        let (p, b) = (bodies[pl].x, bodies[q].x);
        point_contact::kinematics(p, b, [b[0], p[1]], n)
    };
    inter.push(Interaction::new(
        Kind::PlateTie,
        8,
        1,
        tie(8, 1, [0.0, 1.0]),
        elastic(),
    ));
    inter.push(Interaction::new(
        Kind::PlateTie,
        9,
        4,
        tie(9, 4, [0.0, -1.0]),
        elastic(),
    ));

    let mut fixed = vec![[false; 3]; bodies.len()];
    fixed[8] = [true; 3];
    let load = [(9, 1, -1.0)];
    Model::from_parts(bodies, &fixed, inter, &load, &load, None, 10.0).expect("tiny model")
}

/// Committed states: contact 0 half damaged and open, contact 4 broken, contact 5 slightly
/// damaged, the joint carrying an axial force.
fn damage_model(m: &mut Model) {
    let c = &mut m.interactions[0].committed;
    c.damage = 0.5;
    c.rel = [0.02, 0.003, 0.0];
    c.force = [12.5, -3.25, 0.0];
    let c = &mut m.interactions[4].committed;
    c.damage = 1.0;
    c.rel = [0.1, 0.0, 0.0];
    let c = &mut m.interactions[5].committed;
    c.damage = 0.05;
    c.rel = [-0.01, 0.0, 0.0];
    c.force = [-40.0, 7.0, 0.0];
    m.interactions[7].committed.force = [250.0, 0.0, 0.0];
}

/// A displacement with distinct values on every equation.
fn displacement(m: &Model) -> Vec<f64> {
    (0..m.n_eq())
        .map(|e| 1e-3 * (e as f64 + 1.0) * if e % 2 == 0 { 1.0 } else { -0.7 })
        .collect()
}

fn temp_dir(name: &str) -> PathBuf {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let d = std::env::temp_dir().join(format!("rcdem-output-{name}-{}-{t}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// Remove a test's directory unless `RCDEM_KEEP_OUTPUT` is set (to look at the files).
fn clean(dir: &Path) {
    if std::env::var_os("RCDEM_KEEP_OUTPUT").is_none() {
        let _ = std::fs::remove_dir_all(dir);
    } else {
        eprintln!("kept {}", dir.display());
    }
}

// ---------------------------------------------------------------------------------------------
// ParaView series

/// Values of a `DataArray` (checking its component count).
fn values(a: &Element) -> Vec<f64> {
    a.text
        .split_whitespace()
        .map(|v| v.parse::<f64>().unwrap_or_else(|e| panic!("{v}: {e}")))
        .collect()
}

fn array<'a>(root: &'a Element, name: &str) -> &'a Element {
    root.find_all("DataArray")
        .into_iter()
        .find(|a| a.attr("Name") == Some(name))
        .unwrap_or_else(|| panic!("no DataArray {name}"))
}

fn piece(root: &Element) -> (usize, usize) {
    let p = root.find_all("Piece");
    assert_eq!(p.len(), 1);
    let n = |k: &str| {
        p[0].attr(k)
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{k}"))
    };
    (n("NumberOfPoints"), n("NumberOfCells"))
}

/// Every data array under `section` has `tuples × components` values.
fn check_lengths(root: &Element, section: &str, tuples: usize) {
    let s = root.find_all(section);
    assert_eq!(s.len(), 1, "one {section}");
    for a in s[0].find_all("DataArray") {
        let comps: usize = a
            .attr("NumberOfComponents")
            .unwrap_or("1")
            .parse()
            .unwrap_or(0);
        assert_eq!(
            values(a).len(),
            tuples * comps,
            "{section}/{:?}",
            a.attr("Name")
        );
    }
}

#[test]
fn vtk_particles_and_contacts_round_trip() {
    let mut m = tiny_model();
    damage_model(&mut m);
    let u = displacement(&m);
    let dir = temp_dir("vtk");
    let mut series = vtk::VtkSeries::new(&dir.join("vtk")).expect("series");
    series.write(7, 12.34, &m, &u).expect("write");
    let vdir = dir.join("vtk");

    let p = read_xml(&vdir.join("particles_000007.vtu"));
    assert_eq!(p.name, "VTKFile");
    assert_eq!(p.attr("type"), Some("UnstructuredGrid"));
    let nb = m.bodies.len();
    assert_eq!(piece(&p), (nb, nb));
    check_lengths(&p, "PointData", nb);
    check_lengths(&p, "Points", nb);
    let types = values(array(&p, "types"));
    assert!(types.iter().all(|&t| t == 1.0), "VTK_VERTEX");
    assert_eq!(
        values(array(&p, "connectivity")),
        (0..nb).map(|k| k as f64).collect::<Vec<_>>()
    );
    let pts = values(array(&p, "Points"));
    let disp = values(array(&p, "displacement"));
    let rot = values(array(&p, "rotation"));
    let radius = values(array(&p, "radius"));
    let kind = values(array(&p, "kind"));
    for (b, body) in m.bodies.iter().enumerate() {
        let d = m.body_displacement(b, &u);
        assert_eq!(pts[3 * b], body.x[0] + d[0], "x of {b}");
        assert_eq!(pts[3 * b + 1], body.x[1] + d[1], "y of {b}");
        assert_eq!(pts[3 * b + 2], 0.0);
        assert_eq!(
            [disp[3 * b], disp[3 * b + 1], disp[3 * b + 2]],
            [d[0], d[1], 0.0]
        );
        assert_eq!(rot[b], d[2]);
        assert_eq!(radius[b], body.size);
        let code = match body.kind {
            BodyKind::Aggregate => 0.0,
            BodyKind::Filler => 1.0,
            BodyKind::BarSegment => 2.0,
            BodyKind::Plate => 3.0,
        };
        assert_eq!(kind[b], code, "kind of body {b}");
    }
    assert_eq!(values(array(&p, "load_kn")), vec![12.34]);
    // the fixed plate does not move
    assert_eq!(&disp[3 * 8..3 * 8 + 3], &[0.0, 0.0, 0.0]);

    let c = read_xml(&vdir.join("contacts_000007.vtu"));
    let ni = m.interactions.len();
    assert_eq!(piece(&c), (nb, ni));
    check_lengths(&c, "CellData", ni);
    check_lengths(&c, "Points", nb);
    assert!(
        values(array(&c, "types")).iter().all(|&t| t == 3.0),
        "VTK_LINE"
    );
    let conn = values(array(&c, "connectivity"));
    let offsets = values(array(&c, "offsets"));
    assert_eq!(conn.len(), 2 * ni);
    assert_eq!(
        offsets,
        (1..=ni).map(|k| 2.0 * k as f64).collect::<Vec<_>>()
    );
    for (k, i) in m.interactions.iter().enumerate() {
        assert_eq!(
            [conn[2 * k], conn[2 * k + 1]],
            [i.a as f64, i.b as f64],
            "cell {k}"
        );
    }
    assert_eq!(
        values(array(&c, "Points")),
        pts,
        "same points in both files"
    );
    let damage = values(array(&c, "damage"));
    let mut expected = vec![0.0; ni];
    expected[0] = 0.5;
    expected[4] = 1.0;
    expected[5] = 0.05;
    assert_eq!(damage, expected);
    let opening = values(array(&c, "crack_opening"));
    assert_eq!(opening[0], 0.02 * 0.5);
    assert_eq!(opening[4], 0.1);
    assert_eq!(opening[5], 0.0, "closed contact has no opening");
    let fnorm = values(array(&c, "normal_force"));
    let fshear = values(array(&c, "shear_force"));
    assert_eq!((fnorm[0], fshear[0]), (12.5, -3.25));
    assert_eq!((fnorm[5], fshear[5]), (-40.0, 7.0));
    assert_eq!(fnorm[7], 250.0);
    let kinds = values(array(&c, "kind"));
    assert_eq!(kinds, vec![0., 0., 0., 0., 0., 0., 0., 1., 2., 2., 3., 3.]);

    // a too short displacement vector is refused, not a panic
    let err = series.write(8, 0.0, &m, &u[..3]).expect_err("short u");
    assert_eq!(err.kind(), std::io::ErrorKind::InvalidInput);
    assert_eq!(series.written(), 1);
    clean(&dir);
}

#[test]
fn the_pvd_lists_every_file_written_and_stays_valid() {
    let mut m = tiny_model();
    let u = displacement(&m);
    let dir = temp_dir("pvd");
    let vdir = dir.join("nested").join("vtk");
    let mut series = vtk::VtkSeries::new(&vdir).expect("series");
    assert!(vdir.is_dir());
    let steps = [0usize, 5, 12, 130];
    for (k, &s) in steps.iter().enumerate() {
        damage_model(&mut m);
        series.write(s, k as f64, &m, &u).expect("write");
        assert_eq!(series.written(), k + 1);
        // after every write the collection is complete and parses
        let pvd = read_xml(&vdir.join("series.pvd"));
        assert_eq!(pvd.attr("type"), Some("Collection"));
        assert_eq!(pvd.find_all("DataSet").len(), 2 * (k + 1));
    }
    // rewriting a step replaces it
    series.write(12, 99.0, &m, &u).expect("rewrite");
    assert_eq!(series.written(), steps.len());
    let pvd = read_xml(&vdir.join("series.pvd"));
    let sets = pvd.find_all("DataSet");
    let mut listed: Vec<String> = sets
        .iter()
        .map(|d| d.attr("file").unwrap_or("").to_string())
        .collect();
    for d in &sets {
        let file = d.attr("file").unwrap_or("");
        let step: usize = d
            .attr("timestep")
            .and_then(|t| t.parse().ok())
            .expect("timestep");
        assert!(
            file.ends_with(&format!("_{step:06}.vtu")),
            "{file} at {step}"
        );
        let part = d.attr("part").expect("part");
        assert_eq!(
            part == "0",
            file.starts_with("particles_"),
            "{file} in part {part}"
        );
        read_xml(&vdir.join(file));
    }
    listed.sort();
    let mut on_disk: Vec<String> = std::fs::read_dir(&vdir)
        .expect("dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".vtu"))
        .collect();
    on_disk.sort();
    assert_eq!(
        listed, on_disk,
        "the collection lists exactly the files written"
    );
    assert_eq!(listed.len(), 2 * steps.len());
    assert!(!vdir.join("series.pvd.tmp").exists());
    let c = read_xml(&vdir.join("contacts_000012.vtu"));
    assert_eq!(values(array(&c, "load_kn")), vec![99.0]);
    clean(&dir);
}

// ---------------------------------------------------------------------------------------------
// Crack picture

fn circles_under(root: &Element, id: &str) -> Vec<[f64; 3]> {
    let g = root.by_id(id).unwrap_or_else(|| panic!("no group {id}"));
    g.find_all("circle")
        .iter()
        .map(|c| {
            let f = |k: &str| {
                c.attr(k)
                    .and_then(|v| v.parse::<f64>().ok())
                    .unwrap_or(f64::NAN)
            };
            [f("cx"), f("cy"), f("r")]
        })
        .collect()
}

fn lines_under(root: &Element, id: &str) -> Vec<([f64; 4], String)> {
    let g = root.by_id(id).unwrap_or_else(|| panic!("no group {id}"));
    let mut out = Vec::new();
    collect_lines(g, "", &mut out);
    out
}

/// Lines with their (inherited) stroke.
fn collect_lines(e: &Element, stroke: &str, out: &mut Vec<([f64; 4], String)>) {
    let stroke = e.attr("stroke").unwrap_or(stroke);
    if e.name == "line" {
        let f = |k: &str| {
            e.attr(k)
                .and_then(|v| v.parse::<f64>().ok())
                .unwrap_or(f64::NAN)
        };
        out.push(([f("x1"), f("y1"), f("x2"), f("y2")], stroke.to_string()));
    }
    for c in &e.children {
        collect_lines(c, stroke, out);
    }
}

#[test]
fn cracks_svg_undeformed_marks_sit_on_the_contact_points() {
    let mut m = tiny_model();
    damage_model(&mut m);
    let dir = temp_dir("cracks0");
    let path = dir.join("cracks.svg");
    let title = "tiny <beam> & bar";
    cracks::write_cracks_svg(&path, &m, &vec![0.0; m.n_eq()], title).expect("write");
    let root = read_xml(&path);
    assert_eq!(root.name, "svg");
    assert!(root.all_text().contains(title), "title");
    let circles = circles_under(&root, "particles");
    assert_eq!(circles.len(), m.particles);
    assert_eq!(circles_under(&root, "aggregates").len(), 3);
    assert_eq!(circles_under(&root, "fillers").len(), 3);
    for (c, b) in circles
        .iter()
        .zip(m.bodies.iter().filter(|b| b.kind == BodyKind::Aggregate))
    {
        // aggregates first: bodies 0, 2, 4; drawn at (x, −y)
        assert!(
            (c[0] - b.x[0]).abs() < 0.006 && (c[1] + b.x[1]).abs() < 0.006,
            "{c:?} vs {:?}",
            b.x
        );
        assert!((c[2] - b.size).abs() < 0.006);
    }
    let bars = lines_under(&root, "bars");
    assert_eq!(bars.len(), 2);
    assert!(
        (bars[0].0[0] - 0.0).abs() < 0.006 && (bars[0].0[2] - PITCH).abs() < 0.006,
        "{:?}",
        bars[0]
    );
    assert_eq!(
        root.by_id("plates")
            .expect("plates")
            .find_all("polygon")
            .len(),
        2
    );

    let marks = lines_under(&root, "cracks");
    let damaged: Vec<usize> = (0..m.interactions.len())
        .filter(|&k| m.interactions[k].committed.damage > 0.0)
        .collect();
    assert_eq!(marks.len(), damaged.len(), "one mark per damaged contact");
    let broken_colour = cracks::class_colour(cracks::DAMAGE_BINS);
    let mut seen = vec![false; marks.len()];
    for &k in &damaged {
        let i = &m.interactions[k];
        let (a, b) = (&m.bodies[i.a], &m.bodies[i.b]);
        let l = (b.x[0] - a.x[0]).hypot(b.x[1] - a.x[1]);
        let n = [(b.x[0] - a.x[0]) / l, (b.x[1] - a.x[1]) / l];
        let da = a.size + 0.5 * (l - a.size - b.size);
        let c = [a.x[0] + da * n[0], -(a.x[1] + da * n[1])];
        let found = marks.iter().position(|(p, _)| {
            let mid = [0.5 * (p[0] + p[2]), 0.5 * (p[1] + p[3])];
            (mid[0] - c[0]).abs() < 0.011 && (mid[1] - c[1]).abs() < 0.011
        });
        let j = found.unwrap_or_else(|| {
            panic!("no mark at the contact point {c:?} of contact {k}: {marks:?}")
        });
        seen[j] = true;
        let (p, colour) = &marks[j];
        let (dx, dy) = (p[2] - p[0], -(p[3] - p[1]));
        let len = dx.hypot(dy);
        assert!(
            (len - 2.0 * a.size.min(b.size)).abs() < 0.02,
            "length {len} of mark {k}"
        );
        assert!(
            (dx * n[0] + dy * n[1]).abs() < 0.02,
            "mark {k} not perpendicular to the normal"
        );
        assert_eq!(
            *colour == broken_colour,
            i.committed.damage >= cracks::BROKEN,
            "colour of mark {k}"
        );
        assert_eq!(
            *colour,
            cracks::class_colour(cracks::damage_class(i.committed.damage))
        );
    }
    assert!(seen.iter().all(|&s| s));
    clean(&dir);
}

#[test]
fn cracks_svg_magnifies_the_displacement_to_two_percent_of_the_length() {
    let mut m = tiny_model();
    damage_model(&mut m);
    let u = displacement(&m);
    let dir = temp_dir("cracks1");
    let path = dir.join("cracks.svg");
    cracks::write_cracks_svg(&path, &m, &u, "deformed").expect("write");
    let root = read_xml(&path);
    let disp = cracks::body_displacements(&m, &u).expect("disp");
    let f = cracks::magnification(&m, &disp);
    let umax = cracks::max_translation(&disp);
    let bb = cracks::specimen_box(&m);
    let length = (bb[2] - bb[0]).max(bb[3] - bb[1]);
    let frac = f * umax / length;
    assert!(
        (frac - 0.02).abs() < 0.001,
        "largest displacement drawn at {frac} of the length"
    );
    assert!(
        root.all_text().contains(&format!("×{}", svg::sig(f, 2))),
        "factor in the caption"
    );
    let mut drawn = circles_under(&root, "aggregates");
    drawn.extend(circles_under(&root, "fillers"));
    let order = [0usize, 2, 4, 1, 3, 5];
    for (c, &b) in drawn.iter().zip(&order) {
        let x = m.bodies[b].x;
        let d = disp[b];
        let (ex, ey) = (x[0] + f * d[0], -(x[1] + f * d[1]));
        assert!(
            (c[0] - ex).abs() < 0.006 && (c[1] - ey).abs() < 0.006,
            "particle {b}: {c:?} vs ({ex}, {ey})"
        );
    }
    assert_eq!(lines_under(&root, "cracks").len(), 3);
    // no displacement: factor 1, still a valid picture
    assert_eq!(
        cracks::magnification(&m, &vec![[0.0; 3]; m.bodies.len()]),
        1.0
    );
    let err = cracks::write_cracks_svg(&path, &m, &u[..2], "short").expect_err("short u");
    assert_eq!(err.kind(), std::io::ErrorKind::InvalidInput);
    clean(&dir);
}

#[test]
fn cracks_svg_stays_compact_for_many_particles() {
    // 120 × 125 = 15,000 particles on a grid, every horizontal contact damaged
    let (nx, ny) = (120usize, 125usize);
    let mut bodies = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let kind = if (i + j) % 3 == 0 {
                BodyKind::Aggregate
            } else {
                BodyKind::Filler
            };
            bodies.push(Body {
                kind,
                x: [i as f64 * 2.05, j as f64 * 2.05],
                size: 1.0,
                axis: [1.0, 0.0],
            });
        }
    }
    let mut inter = Vec::new();
    for j in 0..ny {
        for i in 0..nx - 1 {
            let (a, b) = (j * nx + i, j * nx + i + 1);
            let kin = DiscPair::new(bodies[a].x, 1.0, bodies[b].x, 1.0).kinematics();
            let mut c = Interaction::new(Kind::ParticleParticle, a, b, kin, softening_law());
            if i == nx / 2 {
                c.committed.damage = (j as f64 / ny as f64).min(1.0);
            }
            inter.push(c);
        }
    }
    let mut fixed = vec![[false; 3]; bodies.len()];
    fixed[0] = [true; 3];
    let m = Model::from_parts(bodies, &fixed, inter, &[], &[], None, 1.0).expect("model");
    let dir = temp_dir("cracks-big");
    let path = dir.join("cracks.svg");
    let u: Vec<f64> = (0..m.n_eq()).map(|e| 1e-4 * (e % 7) as f64).collect();
    cracks::write_cracks_svg(&path, &m, &u, "15,000 particles").expect("write");
    let size = std::fs::metadata(&path).expect("meta").len();
    assert!(size < 1_500_000, "{size} bytes for 15,000 particles");
    let root = read_xml(&path);
    assert_eq!(circles_under(&root, "particles").len(), 15_000);
    assert_eq!(
        lines_under(&root, "cracks").len(),
        ny - 1,
        "contact of row 0 has no damage"
    );
    clean(&dir);
}

// ---------------------------------------------------------------------------------------------
// Curves

/// A three-point-bending-like path: linear rise, peak at step 8, softening with two snap-backs.
fn records(cmod: bool) -> Vec<StepRecord> {
    let mut r = Vec::new();
    let mut d = 0.0;
    for k in 0..20 {
        let (load, step) = if k <= 8 {
            (1.5 * (k + 1) as f64, 0.01)
        } else {
            (13.5 - 0.6 * (k - 8) as f64, 0.02)
        };
        let snap = k == 10 || k == 11;
        d += if snap { -0.004 } else { step };
        r.push(StepRecord {
            step: k + 1,
            control: "cmod".into(),
            load_kn: load,
            deflection_mm: d,
            cmod_mm: if cmod { 0.004 * (k * k) as f64 } else { 0.0 },
            snap_back: snap as u8,
            ..Default::default()
        });
    }
    r
}

fn polyline(root: &Element, id: &str) -> Vec<[f64; 2]> {
    let p = root.by_id(id).unwrap_or_else(|| panic!("no {id}"));
    assert_eq!(p.name, "polyline");
    p.attr("points")
        .expect("points")
        .split_whitespace()
        .map(|xy| {
            let (x, y) = xy.split_once(',').expect("x,y");
            [x.parse().expect("x"), y.parse().expect("y")]
        })
        .collect()
}

/// The pixel points are an image of the data points under `x ↦ a + b x`, `y ↦ c − d y` with
/// `b, d > 0` (to the rounding of 0.01 px).
fn check_affine(px: &[[f64; 2]], data: &[[f64; 2]]) {
    assert_eq!(px.len(), data.len());
    // scales from the farthest points in x and in y (rounding errors shrink with the distance)
    let far = |c: usize| {
        (0..data.len())
            .max_by(|&p, &q| {
                (data[p][c] - data[0][c])
                    .abs()
                    .total_cmp(&(data[q][c] - data[0][c]).abs())
            })
            .unwrap_or(0)
    };
    let (i, jx, jy) = (0, far(0), far(1));
    let bx = (px[jx][0] - px[i][0]) / (data[jx][0] - data[i][0]);
    let by = (px[jy][1] - px[i][1]) / (data[jy][1] - data[i][1]);
    assert!(bx > 0.0 && by < 0.0, "x to the right, y up: {bx} {by}");
    for (p, d) in px.iter().zip(data) {
        let ex = px[i][0] + bx * (d[0] - data[i][0]);
        let ey = px[i][1] + by * (d[1] - data[i][1]);
        assert!(
            (p[0] - ex).abs() < 0.05 && (p[1] - ey).abs() < 0.05,
            "{p:?} vs ({ex}, {ey})"
        );
    }
}

#[test]
fn curve_svg_has_both_panels_snap_backs_and_the_peak() {
    let rec = records(true);
    let dir = temp_dir("curve");
    let path = dir.join("curve.svg");
    curve::write_curve_svg(&path, "Beam AE0 & co", &rec).expect("write");
    let root = read_xml(&path);
    let text = root.all_text();
    assert!(text.contains("Beam AE0 & co"));
    for label in ["Load P (kN)", "Deflection δ (mm)", "CMOD (mm)"] {
        assert!(text.contains(label), "axis label {label}");
    }
    let defl = polyline(&root, "curve_deflection");
    assert_eq!(
        defl.len(),
        rec.len() + 1,
        "one point per record plus the origin"
    );
    let data: Vec<[f64; 2]> = std::iter::once([0.0, 0.0])
        .chain(rec.iter().map(|r| [r.deflection_mm, r.load_kn]))
        .collect();
    check_affine(&defl, &data);
    let cm = polyline(&root, "curve_cmod");
    assert_eq!(cm.len(), rec.len() + 1);
    let data_c: Vec<[f64; 2]> = std::iter::once([0.0, 0.0])
        .chain(rec.iter().map(|r| [r.cmod_mm, r.load_kn]))
        .collect();
    check_affine(&cm, &data_c);
    // snap-back dots on the curve at those steps
    let dots = root
        .by_id("snap_back_deflection")
        .expect("snap group")
        .find_all("circle");
    assert_eq!(dots.len(), 2);
    for (dot, k) in dots.iter().zip([10usize, 11]) {
        let cx: f64 = dot.attr("cx").and_then(|v| v.parse().ok()).expect("cx");
        let cy: f64 = dot.attr("cy").and_then(|v| v.parse().ok()).expect("cy");
        assert!((cx - defl[k + 1][0]).abs() < 0.01 && (cy - defl[k + 1][1]).abs() < 0.01);
    }
    assert_eq!(curve::peak_index(&rec), Some(8));
    assert!(text.contains("peak 13.5 kN"), "peak label");
    assert!(root.by_id("peak_deflection").is_some() && root.by_id("peak_cmod").is_some());
    // load tick labels (right-aligned) are equally spaced round numbers from 0
    let mut ticks: Vec<f64> = root
        .find_all("text")
        .iter()
        .filter(|t| t.attr("text-anchor") == Some("end"))
        .filter_map(|t| t.text.trim().parse::<f64>().ok())
        .collect();
    ticks.sort_by(f64::total_cmp);
    ticks.dedup();
    assert!(
        ticks.len() >= 4 && ticks[0] == 0.0 && *ticks.last().unwrap_or(&0.0) >= 13.5,
        "{ticks:?}"
    );
    let step = ticks[1] - ticks[0];
    let mantissa = step / 10f64.powf(step.log10().floor());
    assert!(
        [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9),
        "step {step}"
    );
    assert!(
        ticks.windows(2).all(|w| (w[1] - w[0] - step).abs() < 1e-9),
        "{ticks:?}"
    );
    clean(&dir);
}

#[test]
fn curve_svg_without_cmod_gauge_has_one_panel() {
    let rec = records(false);
    let dir = temp_dir("curve1");
    let path = dir.join("curve.svg");
    curve::write_curve_svg(&path, "tension", &rec).expect("write");
    let root = read_xml(&path);
    assert_eq!(polyline(&root, "curve_deflection").len(), rec.len() + 1);
    assert!(root.by_id("curve_cmod").is_none());
    assert!(root.all_text().contains("no CMOD gauge"));
    // no records: just the origin, still well-formed
    curve::write_curve_svg(&path, "empty", &[]).expect("write empty");
    let root = read_xml(&path);
    assert_eq!(
        polyline(&root, "curve_deflection"),
        vec![polyline(&root, "curve_deflection")[0]]
    );
    clean(&dir);
}

#[test]
fn overlay_svg_draws_each_run_in_its_colour_with_a_legend() {
    let a = records(true);
    let mut b = records(true);
    b.iter_mut().for_each(|r| r.load_kn *= 0.9);
    let c: Vec<StepRecord> = records(false).into_iter().take(12).collect();
    let dir = temp_dir("overlay");
    let path = dir.join("overlay.svg");
    let runs: [(&str, &[StepRecord]); 3] = [("implicit", &a), ("explicit", &b), ("seed 7", &c)];
    curve::write_overlay_svg(&path, "solvers", &runs).expect("write");
    let root = read_xml(&path);
    let text = root.all_text();
    let mut colours = Vec::new();
    for (k, (name, rec)) in runs.iter().enumerate() {
        assert!(text.contains(name), "legend names {name}");
        let id = format!("curve_{k}");
        assert_eq!(polyline(&root, &id).len(), rec.len() + 1);
        colours.push(
            root.by_id(&id)
                .and_then(|p| p.attr("stroke"))
                .expect("stroke")
                .to_string(),
        );
    }
    colours.sort();
    colours.dedup();
    assert_eq!(colours.len(), 3, "distinct colours");
    assert!(
        text.contains("peak 12.15 kN"),
        "peak of the second run in the legend"
    );
    clean(&dir);
}

// ---------------------------------------------------------------------------------------------
// Helpers

#[test]
fn svg_numbers_and_ticks() {
    assert_eq!(svg::coord(1.0), "1");
    assert_eq!(svg::coord(-0.001), "0");
    assert_eq!(svg::coord(12.3456), "12.35");
    assert_eq!(svg::sig(12.345, 3), "12.3");
    assert_eq!(svg::sig(1234.5, 2), "1200");
    assert_eq!(svg::sig(0.0012345, 2), "0.0012");
    assert_eq!(svg::escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    let (a, b, s) = svg::nice_range(0.0, 0.87, 6);
    assert_eq!(s, 0.2);
    assert!(a == 0.0 && (b - 1.0).abs() < 1e-12);
    let (a, b, s) = svg::nice_range(-3.0, 47.0, 6);
    assert_eq!((a, b, s), (-10.0, 50.0, 10.0));
    assert_eq!(svg::nice_range(0.0, 0.0, 6), (0.0, 1.0, 0.2));
    assert_eq!(svg::decimals_for(0.2), 1);
    assert_eq!(svg::decimals_for(0.1), 1);
    assert_eq!(svg::decimals_for(1.0), 0);
    assert_eq!(svg::decimals_for(0.05), 2);
    assert_eq!(svg::decimals_for(10.0), 0);
    assert_eq!(svg::ticks(0.0, 1.0, 0.2).len(), 6);
    assert_eq!(vtk::number(0.5), "0.5");
    assert_eq!(vtk::number(1e-7), "1e-7");
    assert_eq!(vtk::number(f64::NAN), "0");
    assert_eq!(vtk::number(-2.5e20).parse::<f64>(), Ok(-2.5e20));
}
