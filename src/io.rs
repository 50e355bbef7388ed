//! The file-system edge of the library: reading labels files, image folders
//! and meshes; writing outputs atomically (temporary file + rename), so a
//! failed run leaves no half-written file.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::labels::{parse_labels, ModelBase, RawAspectData};

/// Reads a file to a string, naming the file on failure.
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    String::from_utf8(bytes).map_err(|_| Error::bad_file(path, "not UTF-8 text"))
}

/// Loads one labels file: one object, or several when the file holds a
/// model base (`{"objects": [...]}`).
pub fn load_labels(path: &Path) -> Result<Vec<RawAspectData>> {
    let text = read_text(path)?;
    parse_labels(&text).map_err(|source| Error::Labels {
        path: path.to_path_buf(),
        source,
    })
}

/// Loads labels files into one model base (shared feature list, unique
/// object names). The error names the file that breaks the model base.
pub fn load_model_base(paths: &[PathBuf]) -> Result<ModelBase> {
    let mut objects = Vec::new();
    let mut origin = Vec::new();
    for p in paths {
        for o in load_labels(p)? {
            objects.push(o);
            origin.push(p.clone());
        }
    }
    ModelBase::new(objects).map_err(|source| {
        // Point at the file of the offending object when the field names one.
        let idx = source
            .field
            .strip_prefix("objects[")
            .and_then(|s| s.split(']').next())
            .and_then(|s| s.parse::<usize>().ok());
        let path = idx
            .and_then(|i| origin.get(i).cloned())
            .or_else(|| paths.first().cloned())
            .unwrap_or_default();
        Error::Labels { path, source }
    })
}

/// Writes `contents` to `path` atomically: a temporary file in the same
/// folder, then a rename. Creates the parent folder when needed.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, contents).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(&tmp, e)
    })?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// Writes several files so that either all appear or (on an error before
/// the renames) none: every file is first written to a temporary name, then
/// all are renamed.
pub fn write_all_atomic(files: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    let mut staged: Vec<(PathBuf, PathBuf)> = Vec::new();
    let cleanup = |staged: &[(PathBuf, PathBuf)]| {
        for (tmp, _) in staged {
            let _ = std::fs::remove_file(tmp);
        }
    };
    for (path, contents) in files {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if let Err(e) = std::fs::create_dir_all(&dir) {
            cleanup(&staged);
            return Err(Error::io(&dir, e));
        }
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
        if let Err(e) = std::fs::write(&tmp, contents) {
            let _ = std::fs::remove_file(&tmp);
            cleanup(&staged);
            return Err(Error::io(&tmp, e));
        }
        staged.push((tmp, path.clone()));
    }
    for (i, (tmp, path)) in staged.iter().enumerate() {
        if let Err(e) = std::fs::rename(tmp, path) {
            cleanup(&staged[i..]);
            return Err(Error::io(path, e));
        }
    }
    Ok(())
}

/// Loads a polyhedral mesh (OBJ, STL or OFF, by extension) and validates
/// it; errors name the file.
pub fn load_mesh(path: &Path) -> Result<crate::cad::Polyhedron> {
    use crate::cad::{parse_mesh, MeshFormat, Polyhedron, PolyhedronConfig};
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let format = MeshFormat::from_extension(ext)
        .ok_or_else(|| Error::bad_file(path, "unknown mesh format: expected .obj, .stl or .off"))?;
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    parse_mesh(&bytes, format)
        .and_then(|m| Polyhedron::from_mesh(&m, &PolyhedronConfig::default()))
        .map_err(|e| Error::bad_file(path, e.reason))
}

/// The entries (files and folders) of a folder, unsorted; an error names
/// the folder.
pub fn list_folder(dir: &Path) -> Result<Vec<PathBuf>> {
    let rd = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    rd.map(|e| e.map(|e| e.path()).map_err(|err| Error::io(dir, err)))
        .collect()
}

/// Reads a whole file as bytes, naming the file on failure.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| Error::io(path, e))
}
