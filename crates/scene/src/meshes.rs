//! Mesh leaves that name a file (`Mesh(file: "bunny.obj")`): the kernels
//! never read files, so the scene reader loads them, relative to the
//! scene file's folder, through blobtree-mesh's readers (OBJ, STL, PLY,
//! glTF). Each file is read once however many leaves name it.

use blobtree_field::{ModelError, Node, Shape, ShapeLeaf};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

type Geometry = Arc<(Vec<glam::DVec3>, Vec<[u32; 3]>, Vec<glam::DVec3>)>;

/// Loads every mesh file under `n` (at `path`, for errors).
pub(crate) fn load_files(n: &mut Node, dir: &Path, path: &str) -> Result<(), ModelError> {
    let mut cache = HashMap::new();
    load_in(n, dir, path, &mut cache)
}

fn load_in(
    n: &mut Node,
    dir: &Path,
    path: &str,
    cache: &mut HashMap<PathBuf, Geometry>,
) -> Result<(), ModelError> {
    if !needs_loading(n) {
        return Ok(());
    }
    match n {
        Node::Shape(ShapeLeaf {
            shape: Shape::Mesh(m),
            ..
        }) => {
            let file = m.source().file.clone().unwrap_or_default();
            let full = dir.join(&file);
            let g = match cache.get(&full) {
                Some(g) => g.clone(),
                None => {
                    let read = blobtree_mesh::Mesh::read(&full).map_err(|e| ModelError {
                        path: format!("{path}.shape.file"),
                        message: format!("cannot read the mesh: {e}"),
                        at: None,
                    })?;
                    let normals = read.normals.iter().map(|n| n.as_dvec3()).collect();
                    let g = Arc::new((read.positions, read.triangles, normals));
                    cache.insert(full, g.clone());
                    g
                }
            };
            *m = m.clone().loaded(g.0.clone(), g.1.clone(), g.2.clone());
            Ok(())
        }
        Node::Primitive(_) | Node::Shape(_) => Ok(()),
        Node::Transform { child, .. } | Node::Warp { child, .. } => {
            load_in(Arc::make_mut(child), dir, &format!("{path}.child"), cache)
        }
        Node::Complement { child } => load_in(child, dir, &format!("{path}.child"), cache),
        Node::Blend { children }
        | Node::Union { children }
        | Node::Intersection { children }
        | Node::Clip { children }
        | Node::Difference { children }
        | Node::SmoothUnion { children, .. } => {
            for (i, c) in children.iter_mut().enumerate() {
                load_in(c, dir, &format!("{path}.children[{i}]"), cache)?;
            }
            Ok(())
        }
    }
}

/// Whether a mesh under `n` still has to be read.
fn needs_loading(n: &Node) -> bool {
    match n {
        Node::Shape(ShapeLeaf {
            shape: Shape::Mesh(m),
            ..
        }) => m.needs_loading(),
        _ => n.children().into_iter().any(needs_loading),
    }
}

/// After a trip through serde (which writes a file's mesh as its name),
/// gives `to` the geometry its twin `from` had loaded: the two trees have
/// the same shape, as animation tracks change numbers only.
pub(crate) fn carry_over(to: &mut Node, from: &Node) {
    if !needs_loading(to) {
        return;
    }
    match (to, from) {
        (
            Node::Shape(ShapeLeaf {
                shape: Shape::Mesh(m),
                ..
            }),
            Node::Shape(ShapeLeaf {
                shape: Shape::Mesh(f),
                ..
            }),
        ) if m.needs_loading() && m.source().file == f.source().file => {
            let s = f.source();
            *m = m
                .clone()
                .loaded(s.vertices.clone(), s.triangles.clone(), s.normals.clone());
        }
        (Node::Transform { child: a, .. }, Node::Transform { child: b, .. })
        | (Node::Warp { child: a, .. }, Node::Warp { child: b, .. }) => {
            carry_over(Arc::make_mut(a), b)
        }
        (Node::Complement { child: a }, Node::Complement { child: b }) => carry_over(a, b),
        (
            Node::Blend { children: a }
            | Node::Union { children: a }
            | Node::Intersection { children: a }
            | Node::Clip { children: a }
            | Node::Difference { children: a }
            | Node::SmoothUnion { children: a, .. },
            Node::Blend { children: b }
            | Node::Union { children: b }
            | Node::Intersection { children: b }
            | Node::Clip { children: b }
            | Node::Difference { children: b }
            | Node::SmoothUnion { children: b, .. },
        ) => a.iter_mut().zip(b).for_each(|(a, b)| carry_over(a, b)),
        _ => {}
    }
}

/// The mesh files a scene read (each once), resolved against the scene
/// file's folder as loading resolves them: what a watcher watches
/// besides the scene itself.
pub fn mesh_files(scene: &crate::Scene, scene_file: &Path) -> Vec<PathBuf> {
    let dir = scene_file.parent().unwrap_or(Path::new(""));
    let mut out: Vec<PathBuf> = Vec::new();
    let mut visit = |n: &Node| {
        if let Node::Shape(ShapeLeaf {
            shape: Shape::Mesh(m),
            ..
        }) = n
        {
            if let Some(f) = &m.source().file {
                let p = dir.join(f);
                if !out.contains(&p) {
                    out.push(p);
                }
            }
        }
    };
    walk(&scene.tree, &mut visit, 0);
    out
}

fn walk(n: &Node, f: &mut dyn FnMut(&Node), depth: usize) {
    if depth > blobtree_field::MAX_DEPTH {
        return;
    }
    f(n);
    for c in n.children() {
        walk(c, f, depth + 1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scene_lists_its_mesh_files_once_each() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/meshes.ron");
        let scene = crate::load(&root).unwrap();
        let files = mesh_files(&scene, &root);
        let names: Vec<String> = files
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["gem.obj", "peanut.stl"]);
        assert!(files.iter().all(|p| p.is_file()), "{files:?}");
    }

    #[test]
    fn an_unreadable_mesh_file_is_located_at_its_name() {
        let text = "(camera: (position: (0, 0, -8), look_at: (0, 0, 0), fov: 50.0), iso: 0.5,\n tree: Shape(shape: Mesh(file: \"no-such.obj\")))";
        let e = crate::parse(text, crate::Format::Ron, "dir/scene.ron").unwrap_err();
        let s = e.to_string();
        assert!(s.starts_with("dir/scene.ron:2:"), "{s}");
        assert!(
            s.contains("tree.shape.file") && s.contains("no-such.obj"),
            "{s}"
        );
    }
}
