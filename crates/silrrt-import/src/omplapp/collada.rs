//! The triangles of a COLLADA (`.dae`) file, in world coordinates: every
//! `<instance_geometry>` of the visual scene (and of the `<library_nodes>`
//! nodes it instances), placed by its nodes' `<matrix>`, `<translate>`,
//! `<rotate>` and `<scale>`. `<triangles>`, `<polylist>` and `<polygons>`
//! are read (polygons as fans); lines carry no surface and are counted as
//! skipped.
//!
//! The axes are Assimp's, which OMPL.app loads meshes with: a file whose
//! `<up_axis>` is `Z_UP` is turned so that its up axis is y, `(x, y, z) ↦
//! (x, z, −y)`, and `X_UP` by `(x, y, z) ↦ (−y, x, z)`. OMPL.app's planar
//! problems are drawn in SketchUp with the plane in x and z of the file, so
//! after the turn the plane is x and y.

use crate::ImportError;
use roxmltree::{Document, Node};
use std::collections::HashMap;

/// A mesh's triangles and the positions its primitives use.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Triangles in world coordinates.
    pub triangles: Vec<[[f64; 3]; 3]>,
    /// Each geometry instance's distinct referenced positions, in world
    /// coordinates: their mean is the mesh's centre as OMPL.app takes it.
    pub positions: Vec<[f64; 3]>,
    /// Line primitives skipped.
    pub skipped_lines: usize,
}

/// A row-major 4 × 4 transform.
type Matrix = [[f64; 4]; 4];

const IDENTITY: Matrix = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// Reads the COLLADA text of `file` (named in errors).
pub fn read_mesh(file: &str, text: &str) -> Result<Mesh, ImportError> {
    let doc = Document::parse(text).map_err(|e| ImportError::field(file, "xml", e.to_string()))?;
    let root = doc.root_element();
    if root.tag_name().name() != "COLLADA" {
        return Err(ImportError::field(
            file,
            "xml",
            format!(
                "the root element is <{}>, not <COLLADA>",
                root.tag_name().name()
            ),
        ));
    }
    let by_id: HashMap<&str, Node> = root
        .descendants()
        .filter_map(|n| n.attribute("id").map(|id| (id, n)))
        .collect();
    let reader = Reader { file, by_id };
    let scene = root
        .descendants()
        .find(|n| n.has_tag_name("instance_visual_scene"))
        .and_then(|n| reader.target(n))
        .or_else(|| root.descendants().find(|n| n.has_tag_name("visual_scene")))
        .ok_or_else(|| ImportError::field(file, "visual_scene", "the file has no visual scene"))?;
    let up = root
        .descendants()
        .find(|n| n.has_tag_name("up_axis"))
        .and_then(|n| n.text())
        .map_or("Y_UP", str::trim);
    let turn = match up {
        "Z_UP" => [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
        "X_UP" => [
            [0.0, -1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
        "Y_UP" => IDENTITY,
        other => {
            return Err(ImportError::field(
                file,
                "asset.up_axis",
                format!("must be X_UP, Y_UP or Z_UP, got {other:?}"),
            ));
        }
    };
    let mut mesh = Mesh::default();
    for node in scene.children().filter(|n| n.has_tag_name("node")) {
        reader.node(node, &turn, &mut mesh, 0)?;
    }
    if mesh.triangles.is_empty() {
        return Err(ImportError::field(
            file,
            "library_geometries",
            "the visual scene places no triangles",
        ));
    }
    Ok(mesh)
}

struct Reader<'a, 'input> {
    file: &'a str,
    by_id: HashMap<&'a str, Node<'a, 'input>>,
}

/// Instances nested deeper than this are taken for a cycle.
const MAX_DEPTH: usize = 64;

impl<'a, 'input> Reader<'a, 'input> {
    fn bad(&self, field: impl Into<String>, problem: impl Into<String>) -> ImportError {
        ImportError::field(self.file, field, problem)
    }

    /// The element a `url="#id"` attribute points at.
    fn target(&self, n: Node) -> Option<Node<'a, 'input>> {
        self.target_of(n, "url")
    }

    fn node(
        &self,
        node: Node,
        parent: &Matrix,
        mesh: &mut Mesh,
        depth: usize,
    ) -> Result<(), ImportError> {
        if depth > MAX_DEPTH {
            return Err(self.bad(
                node_name(node),
                "nodes nest too deep (a cycle of instances?)",
            ));
        }
        let mut m = *parent;
        for t in node.children().filter(|c| c.is_element()) {
            let local = match t.tag_name().name() {
                "matrix" => {
                    let v = self.numbers(t, 16)?;
                    std::array::from_fn(|r| std::array::from_fn(|c| v[4 * r + c]))
                }
                "translate" => {
                    let v = self.numbers(t, 3)?;
                    let mut x = IDENTITY;
                    (x[0][3], x[1][3], x[2][3]) = (v[0], v[1], v[2]);
                    x
                }
                "scale" => {
                    let v = self.numbers(t, 3)?;
                    let mut x = IDENTITY;
                    (x[0][0], x[1][1], x[2][2]) = (v[0], v[1], v[2]);
                    x
                }
                "rotate" => {
                    let v = self.numbers(t, 4)?;
                    rotation([v[0], v[1], v[2]], v[3].to_radians())
                }
                _ => continue,
            };
            m = multiply(&m, &local);
        }
        for c in node.children().filter(|c| c.is_element()) {
            match c.tag_name().name() {
                "node" => self.node(c, &m, mesh, depth + 1)?,
                "instance_node" => {
                    let target = self
                        .target(c)
                        .ok_or_else(|| self.bad(node_name(node), "instance_node points nowhere"))?;
                    self.node(target, &m, mesh, depth + 1)?;
                }
                "instance_geometry" => {
                    let g = self.target(c).ok_or_else(|| {
                        self.bad(node_name(node), "instance_geometry points nowhere")
                    })?;
                    self.geometry(g, &m, mesh)?;
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// The numbers of an element's text, exactly `want` of them.
    fn numbers(&self, n: Node, want: usize) -> Result<Vec<f64>, ImportError> {
        let v = self.all_numbers(n)?;
        if v.len() != want {
            return Err(self.bad(
                element_name(n),
                format!("needs {want} numbers, has {}", v.len()),
            ));
        }
        Ok(v)
    }

    fn all_numbers(&self, n: Node) -> Result<Vec<f64>, ImportError> {
        n.text()
            .unwrap_or("")
            .split_whitespace()
            .map(|t| match t.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(self.bad(element_name(n), format!("{t:?} is not a finite number"))),
            })
            .collect()
    }

    fn geometry(&self, g: Node, m: &Matrix, mesh: &mut Mesh) -> Result<(), ImportError> {
        let Some(body) = g.children().find(|c| c.has_tag_name("mesh")) else {
            return Ok(());
        };
        let gid = format!("geometry {}", g.attribute("id").unwrap_or("?"));
        let mut used = std::collections::BTreeSet::new();
        let mut positions: Option<Vec<[f64; 3]>> = None;
        for prim in body.children().filter(|c| c.is_element()) {
            let kind = prim.tag_name().name();
            if matches!(kind, "lines" | "linestrips") {
                mesh.skipped_lines += 1;
                continue;
            }
            if !matches!(
                kind,
                "triangles" | "polylist" | "polygons" | "trifans" | "tristrips"
            ) {
                continue;
            }
            let field = format!("{gid} <{kind}>");
            let inputs: Vec<Node> = prim
                .children()
                .filter(|c| c.has_tag_name("input"))
                .collect();
            let stride = inputs
                .iter()
                .filter_map(|i| i.attribute("offset")?.parse::<usize>().ok())
                .max()
                .map_or(1, |o| o + 1);
            let vertex = inputs
                .iter()
                .find(|i| i.attribute("semantic") == Some("VERTEX"))
                .ok_or_else(|| self.bad(&field, "has no VERTEX input"))?;
            let offset: usize = vertex
                .attribute("offset")
                .and_then(|o| o.parse().ok())
                .unwrap_or(0);
            if positions.is_none() {
                positions = Some(self.positions(*vertex, &field)?);
            }
            let pos = positions.as_deref().unwrap_or(&[]);
            let corner = |idx: f64| -> Result<usize, ImportError> {
                let k = idx as usize;
                if idx < 0.0 || idx.fract() != 0.0 || k >= pos.len() {
                    return Err(self.bad(
                        &field,
                        format!("index {idx} is not one of the {} positions", pos.len()),
                    ));
                }
                Ok(k)
            };
            // Each polygon as the list of its corners' position indices.
            let mut polys: Vec<Vec<usize>> = Vec::new();
            let ps: Vec<Node> = prim.children().filter(|c| c.has_tag_name("p")).collect();
            let index_of = |p: &Node| -> Result<Vec<usize>, ImportError> {
                let v = self.all_numbers(*p)?;
                if v.len() % stride != 0 {
                    return Err(self.bad(
                        &field,
                        format!("<p> has {} indices, not a multiple of {stride}", v.len()),
                    ));
                }
                v.chunks(stride).map(|c| corner(c[offset])).collect()
            };
            match kind {
                "triangles" => {
                    for p in &ps {
                        let idx = index_of(p)?;
                        if idx.len() % 3 != 0 {
                            return Err(
                                self.bad(&field, "a <p> of triangles needs corners in threes")
                            );
                        }
                        polys.extend(idx.chunks(3).map(|c| c.to_vec()));
                    }
                }
                "polylist" => {
                    let counts = prim
                        .children()
                        .find(|c| c.has_tag_name("vcount"))
                        .ok_or_else(|| self.bad(&field, "has no <vcount>"))?;
                    let counts = self.all_numbers(counts)?;
                    let idx = match ps.first() {
                        Some(p) => index_of(p)?,
                        None => Vec::new(),
                    };
                    let mut at = 0;
                    for n in counts {
                        let end = (n >= 0.0 && n.fract() == 0.0)
                            .then(|| at + n.min(idx.len() as f64 + 1.0) as usize)
                            .filter(|end| *end <= idx.len())
                            .ok_or_else(|| self.bad(&field, "<vcount> runs past <p>"))?;
                        polys.push(idx[at..end].to_vec());
                        at = end;
                    }
                }
                "polygons" | "trifans" => {
                    for p in &ps {
                        polys.push(index_of(p)?);
                    }
                }
                _ => {
                    // Triangle strips: each window of three corners.
                    for p in &ps {
                        let idx = index_of(p)?;
                        polys.extend(idx.windows(3).map(|w| w.to_vec()));
                    }
                }
            }
            for poly in polys {
                used.extend(poly.iter().copied());
                for k in 1..poly.len().saturating_sub(1) {
                    let t = [poly[0], poly[k], poly[k + 1]].map(|i| apply(m, pos[i]));
                    mesh.triangles.push(t);
                }
            }
        }
        if let Some(pos) = positions {
            mesh.positions
                .extend(used.into_iter().map(|i| apply(m, pos[i])));
        }
        Ok(())
    }

    /// The positions behind a VERTEX input: its `<vertices>`, their
    /// POSITION `<source>`, its `<float_array>` read by the accessor's
    /// stride.
    fn positions(&self, vertex: Node, field: &str) -> Result<Vec<[f64; 3]>, ImportError> {
        let source = self
            .target_of(vertex, "source")
            .ok_or_else(|| self.bad(field, "the VERTEX input points nowhere"))?;
        let source = if source.has_tag_name("vertices") {
            let input = source
                .children()
                .find(|c| c.has_tag_name("input") && c.attribute("semantic") == Some("POSITION"))
                .ok_or_else(|| self.bad(field, "<vertices> has no POSITION input"))?;
            self.target_of(input, "source")
                .ok_or_else(|| self.bad(field, "the POSITION input points nowhere"))?
        } else {
            source
        };
        let array = source
            .children()
            .find(|c| c.has_tag_name("float_array"))
            .ok_or_else(|| self.bad(field, "the position source has no <float_array>"))?;
        let values = self.all_numbers(array)?;
        let stride = source
            .descendants()
            .find(|c| c.has_tag_name("accessor"))
            .and_then(|a| a.attribute("stride")?.parse::<usize>().ok())
            .unwrap_or(3);
        if stride < 3 {
            return Err(self.bad(
                field,
                format!("positions need 3 numbers, the stride is {stride}"),
            ));
        }
        Ok(values
            .chunks_exact(stride)
            .map(|c| [c[0], c[1], c[2]])
            .collect())
    }

    /// The element that `n`'s `attribute` (`"#id"`) points at.
    fn target_of(&self, n: Node, attribute: &str) -> Option<Node<'a, 'input>> {
        let url = n.attribute(attribute)?;
        self.by_id
            .get(url.strip_prefix('#').unwrap_or(url))
            .copied()
    }
}

fn node_name(n: Node) -> String {
    format!(
        "node {}",
        n.attribute("id").or(n.attribute("name")).unwrap_or("?")
    )
}

fn element_name(n: Node) -> String {
    let parent = n
        .parent_element()
        .and_then(|p| p.attribute("id").or(p.attribute("name")))
        .unwrap_or("?");
    format!("<{}> of {parent}", n.tag_name().name())
}

fn multiply(a: &Matrix, b: &Matrix) -> Matrix {
    std::array::from_fn(|r| std::array::from_fn(|c| (0..4).map(|k| a[r][k] * b[k][c]).sum()))
}

fn apply(m: &Matrix, p: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|r| m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + m[r][3])
}

/// The rotation by `angle` radians about `axis` (Rodrigues).
fn rotation(axis: [f64; 3], angle: f64) -> Matrix {
    let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    if len == 0.0 {
        return IDENTITY;
    }
    let [x, y, z] = axis.map(|a| a / len);
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0.0],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0.0],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quarter_turn_about_z() {
        let m = rotation([0.0, 0.0, 2.0], std::f64::consts::FRAC_PI_2);
        let p = apply(&m, [1.0, 0.0, 5.0]);
        assert!((p[0]).abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12 && (p[2] - 5.0).abs() < 1e-12);
    }
}
