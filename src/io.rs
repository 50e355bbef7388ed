//! The file-system edge of the library: reading labels files, image folders
//! and meshes with size limits; writing outputs atomically (a file by
//! temporary file + rename, a run folder by staging folder + exchange), so
//! a failed or killed run leaves no half-written result.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::labels::{parse_labels, ModelBase, RawAspectData};

/// Largest input file read whole (labels, AAG and report JSON, manifests,
/// meshes, images), bytes: a device such as `/dev/zero` or a runaway file
/// is refused instead of filling memory.
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// The name of the marker file every output folder written by
/// [`write_folder_atomic`] holds: a folder with it may be replaced whole by
/// the next run; a non-empty folder without it is refused as `--out`.
pub const OUTPUT_MARKER: &str = ".aag-output";

/// The marker's contents.
pub const OUTPUT_MARKER_TEXT: &[u8] =
    b"This folder was written by aag and is replaced whole by the next run that writes it.\n";

/// Reads a file to a string, naming the file on failure. A leading UTF-8
/// byte-order mark is skipped.
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = read_bytes(path)?;
    let mut text = String::from_utf8(bytes).map_err(|e| {
        Error::bad_file(
            path,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

/// Reads a whole regular file as bytes, at most [`MAX_INPUT_BYTES`]; a
/// folder, FIFO, device, dangling symbolic link or larger file is refused
/// with an error naming it.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    read_bytes_limited(path, MAX_INPUT_BYTES)
}

/// [`read_bytes`] with another size limit.
pub fn read_bytes_limited(path: &Path, limit: u64) -> Result<Vec<u8>> {
    use std::io::Read;
    let meta = input_metadata(path)?;
    let too_big = |n: u64| {
        Error::bad_file(
            path,
            format!("the file is {n} bytes, above the limit of {limit} bytes"),
        )
    };
    if meta.len() > limit {
        return Err(too_big(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(too_big(bytes.len() as u64));
    }
    Ok(bytes)
}

/// The metadata of a file the user gave as input: an error names a
/// dangling symbolic link, a folder, or a FIFO/device/socket.
pub fn input_metadata(path: &Path) -> Result<std::fs::Metadata> {
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) => {
            if let Ok(target) = std::fs::read_link(path) {
                if e.kind() == std::io::ErrorKind::NotFound {
                    return Err(Error::bad_file(
                        path,
                        format!(
                            "dangling symbolic link (its target {} does not exist)",
                            target.display()
                        ),
                    ));
                }
            }
            return Err(Error::io(path, e));
        }
    };
    if meta.is_dir() {
        return Err(Error::bad_file(path, "is a folder, expected a file"));
    }
    if !meta.is_file() {
        return Err(Error::bad_file(
            path,
            "not a regular file (a FIFO, device or socket), expected a file",
        ));
    }
    Ok(meta)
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
/// folder (a short name, whatever the length of `path`'s), then a rename.
/// Creates the parent folder when needed; temporary files of killed
/// writes of the same path are removed first. Errors name `path`.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    check_ancestors(path)?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| Error::bad_file(path, "not a file name"))?;
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let tag = staging_tag(name);
    remove_stale_pid_folders(&dir, &format!("{tag}-"));
    let tmp = dir.join(format!("{tag}-{}-file", std::process::id()));
    let result = std::fs::write(&tmp, contents).and_then(|()| std::fs::rename(&tmp, path));
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// Loads a polyhedral mesh (OBJ, STL or OFF, by extension) and validates
/// it; errors name the file.
pub fn load_mesh(path: &Path) -> Result<crate::cad::Polyhedron> {
    use crate::cad::{parse_mesh, MeshFormat, Polyhedron, PolyhedronConfig};
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let format = MeshFormat::from_extension(ext)
        .ok_or_else(|| Error::bad_file(path, "unknown mesh format: expected .obj, .stl or .off"))?;
    let bytes = read_bytes(path)?;
    parse_mesh(&bytes, format)
        .and_then(|m| Polyhedron::from_mesh(&m, &PolyhedronConfig::default()))
        .map_err(|e| Error::bad_file(path, e.reason))
}

/// The object of a Table III run (`aag sphere MESH`, the Python
/// `sphere(mesh)`): `builtin` (the L-block), `builtin:NAME`, or a mesh
/// file read by [`load_mesh`] and named by its stem. An unknown built-in
/// name is an error naming the field `mesh` and the known names.
pub fn load_sphere_object(mesh: &str) -> Result<(String, crate::cad::Polyhedron)> {
    use crate::cad::builtin::{builtin, BUILTIN_NAMES};
    if let Some(rest) = mesh.strip_prefix("builtin") {
        let which = rest
            .strip_prefix(':')
            .unwrap_or(if rest.is_empty() { "lblock" } else { rest });
        let poly = builtin(which).ok_or_else(|| Error::Config {
            name: "mesh",
            reason: format!(
                "unknown built-in object `{which}`; known: {}",
                BUILTIN_NAMES.join(", ")
            ),
        })?;
        return Ok((which.to_string(), poly));
    }
    let path = Path::new(mesh);
    let poly = load_mesh(path)?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "mesh".into());
    Ok((stem, poly))
}

/// The entries (files and folders) of a folder, unsorted; an error names
/// the folder.
pub fn list_folder(dir: &Path) -> Result<Vec<PathBuf>> {
    let rd = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    rd.map(|e| e.map(|e| e.path()).map_err(|err| Error::io(dir, err)))
        .collect()
}

/// The regular files of a folder and its symbolic links to missing files
/// (so that a dangling link is reported when read, not silently dropped),
/// unsorted; sub-folders are left out.
pub fn list_files(dir: &Path) -> Result<Vec<PathBuf>> {
    Ok(list_folder(dir)?
        .into_iter()
        .filter(|p| p.is_file() || (p.is_symlink() && !p.exists()))
        .collect())
}

/// An image file, read whole and decoded with the size limits of
/// [`crate::features::folder::decode_image`].
pub fn read_image(path: &Path) -> Result<image::DynamicImage> {
    read_bytes(path).and_then(|b| crate::features::folder::decode_image(path, &b))
}

/// The images of an object folder, in order: from `manifest` when given
/// (or `manifest.txt` / `images.txt` found in the folder), else the image
/// files in natural order of their names.
pub fn list_images(dir: &Path, manifest: Option<&Path>) -> Result<Vec<PathBuf>> {
    use crate::features::folder;
    let meta = std::fs::metadata(dir).map_err(|e| Error::io(dir, e))?;
    if !meta.is_dir() {
        return Err(Error::bad_file(dir, "not a folder"));
    }
    let found = folder::MANIFEST_NAMES
        .iter()
        .map(|n| dir.join(n))
        .find(|p| p.is_file());
    if let Some(m) = manifest.map(Path::to_path_buf).or(found) {
        let names = folder::parse_manifest(&m, &read_text(&m)?)?;
        let base = m
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| dir.to_path_buf());
        return Ok(names.iter().map(|n| base.join(n)).collect());
    }
    if list_folder(dir)?.is_empty() {
        return Err(Error::bad_file(dir, "the folder is empty"));
    }
    let images = folder::image_files(&list_files(dir)?);
    if images.is_empty() {
        return Err(Error::bad_file(
            dir,
            "the folder holds no images (PNG, JPEG, BMP, TIFF, GIF, PNM)",
        ));
    }
    Ok(images)
}

/// The folder → raw-aspect-data pipeline on a folder of turntable images
/// of one object: [`list_images`], the `truth` file, the camera
/// ([`camera_of_folder`]), then
/// [`crate::features::folder::extract_images`] reading through
/// [`read_bytes`]. The object is named by `cfg.object`, else by the
/// folder's name.
pub fn extract_folder(
    dir: &Path,
    cfg: &crate::features::folder::FolderConfig,
    progress: &dyn crate::progress::Progress,
) -> Result<crate::features::folder::FolderExtraction> {
    use crate::features::folder;
    let images = list_images(dir, cfg.manifest.as_deref())?;
    let object = match &cfg.object {
        Some(o) => o.clone(),
        None => {
            folder::file_name(&std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf()))
        }
    };
    let object = if object.is_empty() {
        "object".to_string()
    } else {
        object
    };
    let truth = match &cfg.truth {
        Some(path) => {
            let t = load_labels(path)?
                .into_iter()
                .next()
                .and_then(|o| o.truth)
                .ok_or_else(|| Error::bad_file(path, "has no `truth`"))?;
            Some((path.as_path(), t))
        }
        None => None,
    };
    let camera = camera_of_folder(dir, cfg)?;
    let with_camera;
    let cfg = if camera != cfg.scene.camera {
        let mut c = cfg.clone();
        c.scene.camera = camera;
        with_camera = c;
        &with_camera
    } else {
        cfg
    };
    let input = folder::FolderImages {
        folder: dir,
        object,
        images: &images,
        read: &read_bytes,
        truth,
    };
    folder::extract_images(input, cfg, progress)
}

/// The camera of an object folder's views: `cfg.scene.camera` when set
/// (the CLI's `--fov/--elevation`), else the `camera` of the folder's or
/// its parent's `manifest.json` (the layout of `aag synth` and
/// scripts/mitsuba), else none (v about the image vertical).
pub fn camera_of_folder(
    dir: &Path,
    cfg: &crate::features::folder::FolderConfig,
) -> Result<Option<crate::synth::TurntableCamera>> {
    if cfg.scene.camera.is_some() {
        return Ok(cfg.scene.camera.clone());
    }
    let abs = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    for d in [Some(abs.as_path()), abs.parent()].into_iter().flatten() {
        let m = d.join("manifest.json");
        if m.is_file() {
            if let Some(cam) = crate::features::scene::camera_of_manifest(&m, &read_text(&m)?)? {
                return Ok(Some(cam));
            }
        }
    }
    Ok(None)
}

/// Checks, before any work, that `out` can become an output folder: it is
/// absent, an empty folder, or a folder an earlier run wrote (it holds
/// [`OUTPUT_MARKER`]); no existing ancestor is a file; and none of
/// `inputs` lies inside it (the folder is replaced whole).
pub fn check_output_folder(out: &Path, inputs: &[PathBuf]) -> Result<()> {
    check_ancestors(out)?;
    match std::fs::metadata(out) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(Error::io(out, e)),
        Ok(m) if !m.is_dir() => {
            return Err(Error::bad_file(
                out,
                "exists and is not a folder (the output is a folder)",
            ))
        }
        Ok(_) => {}
    }
    if !list_folder(out)?.is_empty() && !out.join(OUTPUT_MARKER).is_file() {
        return Err(Error::bad_file(
            out,
            format!(
                "exists, is not empty and was not written by aag (no {OUTPUT_MARKER}); the output folder is replaced whole, so choose a new or empty folder"
            ),
        ));
    }
    check_inputs_outside(out, inputs)
}

/// Checks that `out` can be written as one file: not a folder, no existing
/// ancestor a file, and not one of `inputs`.
pub fn check_output_file(out: &Path, inputs: &[PathBuf]) -> Result<()> {
    check_ancestors(out)?;
    if out.is_dir() {
        return Err(Error::bad_file(out, "is a folder (the output is a file)"));
    }
    if let Ok(o) = std::fs::canonicalize(out) {
        for i in inputs {
            if std::fs::canonicalize(i).is_ok_and(|c| c == o) {
                return Err(Error::bad_file(
                    out,
                    "is one of the inputs and would be overwritten: choose another output file",
                ));
            }
        }
    }
    Ok(())
}

/// Checks that `out` can be a folder that a command writes into (without
/// replacing it whole): not a file, and no existing ancestor a file.
pub fn check_output_location(out: &Path) -> Result<()> {
    check_ancestors(out)?;
    if out.exists() && !out.is_dir() {
        return Err(Error::bad_file(
            out,
            "exists and is not a folder (the output is a folder)",
        ));
    }
    Ok(())
}

/// An error when an existing ancestor of `out` is not a folder.
fn check_ancestors(out: &Path) -> Result<()> {
    for a in out.ancestors().skip(1) {
        if a.as_os_str().is_empty() {
            break;
        }
        match std::fs::metadata(a) {
            Ok(m) if m.is_dir() => return Ok(()),
            Ok(_) => {
                return Err(Error::bad_file(
                    out,
                    format!(
                        "{} is a file, so nothing can be created inside it",
                        a.display()
                    ),
                ))
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(Error::io(a, e)),
        }
    }
    Ok(())
}

fn check_inputs_outside(out: &Path, inputs: &[PathBuf]) -> Result<()> {
    let Ok(o) = std::fs::canonicalize(out) else {
        return Ok(());
    };
    for i in inputs {
        if std::fs::canonicalize(i).is_ok_and(|c| c.starts_with(&o)) {
            return Err(Error::bad_file(
                i,
                format!(
                    "is inside the output folder {}, which this run replaces whole: choose another --out",
                    out.display()
                ),
            ));
        }
    }
    Ok(())
}

/// Writes a whole output folder so that `out` is always either its
/// complete previous state or the complete new one, even after `kill -9`:
/// every file (paths under `out`) and [`OUTPUT_MARKER`] are written into a
/// staging folder beside `out`, which then takes `out`'s place in one
/// rename (on Linux an atomic exchange with the old folder, which is then
/// removed; elsewhere two renames). Files of an earlier run that this one
/// does not write disappear with the old folder. Staging folders of killed
/// runs are removed first. Errors name the final path, never the staging
/// one.
pub fn write_folder_atomic(out: &Path, files: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    check_output_folder(out, &[])?;
    let out_abs = match out.file_name() {
        Some(_) => out.to_path_buf(),
        None => std::fs::canonicalize(out).map_err(|e| Error::io(out, e))?,
    };
    let name = out_abs
        .file_name()
        .ok_or_else(|| Error::bad_file(out, "cannot be replaced as an output folder"))?;
    let parent = match out_abs.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(|e| Error::io(&parent, e))?;
    let tag = staging_tag(name);
    remove_stale_pid_folders(&parent, &format!("{tag}-"));
    let staging = parent.join(format!("{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&staging);
    let result =
        stage_files(&staging, out, files).and_then(|()| swap_into_place(&staging, &out_abs, out));
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&staging);
    }
    result
}

/// The staging-folder prefix of an output folder name: a hash keeps it
/// short whatever the name's length. FNV-1a by hand (a stable hash; std's
/// `DefaultHasher` may change between Rust releases).
fn staging_tag(name: &std::ffi::OsStr) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.as_encoded_bytes() {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!(".aag-stage-{h:016x}")
}

/// Removes the folders and files named `<prefix><pid>` (or
/// `<prefix><pid>-…`) in `dir` whose process is gone: what killed runs
/// were staging. Only on Linux, where `/proc` tells; elsewhere they are
/// left.
pub fn remove_stale_pid_folders(dir: &Path, prefix: &str) {
    let Ok(entries) = list_folder(dir) else {
        return;
    };
    for p in entries {
        let name = p
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let Some(pid) = name
            .strip_prefix(prefix)
            .and_then(|r| r.split('-').next())
            .and_then(|r| r.parse::<u32>().ok())
        else {
            continue;
        };
        if pid != std::process::id() && !process_alive(pid) {
            if p.is_dir() {
                let _ = std::fs::remove_dir_all(&p);
            } else {
                let _ = std::fs::remove_file(&p);
            }
        }
    }
}

#[cfg(target_os = "linux")]
fn process_alive(pid: u32) -> bool {
    Path::new("/proc").join(pid.to_string()).exists()
}

#[cfg(not(target_os = "linux"))]
fn process_alive(_pid: u32) -> bool {
    true
}

/// Writes `files` (paths under `out`) and the marker into `staging`.
fn stage_files(staging: &Path, out: &Path, files: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    std::fs::create_dir(staging).map_err(|e| Error::io(out, e))?;
    let marker = (out.join(OUTPUT_MARKER), OUTPUT_MARKER_TEXT.to_vec());
    for (path, contents) in files.iter().chain(std::iter::once(&marker)) {
        let rel = path.strip_prefix(out).map_err(|_| {
            Error::io(
                path,
                std::io::Error::other(format!("not inside the output folder {}", out.display())),
            )
        })?;
        let to = staging.join(rel);
        if let Some(dir) = to.parent() {
            std::fs::create_dir_all(dir)
                .map_err(|e| Error::io(out.join(rel.parent().unwrap_or(Path::new(""))), e))?;
        }
        std::fs::write(&to, contents).map_err(|e| Error::io(path, e))?;
    }
    Ok(())
}

/// Puts the complete `staging` folder in `out`'s place.
fn swap_into_place(staging: &Path, out_abs: &Path, out: &Path) -> Result<()> {
    if std::fs::symlink_metadata(out_abs).is_err() {
        return std::fs::rename(staging, out_abs).map_err(|e| Error::io(out, e));
    }
    if exchange(staging, out_abs) {
        // `staging` now holds the previous run's files.
        let _ = std::fs::remove_dir_all(staging);
        return Ok(());
    }
    let old = staging.with_file_name(format!(
        "{}-old",
        staging.file_name().unwrap_or_default().to_string_lossy()
    ));
    std::fs::rename(out_abs, &old).map_err(|e| Error::io(out, e))?;
    if let Err(e) = std::fs::rename(staging, out_abs) {
        let _ = std::fs::rename(&old, out_abs);
        return Err(Error::io(out, e));
    }
    let _ = std::fs::remove_dir_all(&old);
    Ok(())
}

/// Atomically exchanges two paths (Linux `renameat2(RENAME_EXCHANGE)`);
/// false when the system or file system cannot.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> bool {
    use rustix::fs::{renameat_with, RenameFlags, CWD};
    renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE).is_ok()
}

#[cfg(not(target_os = "linux"))]
fn exchange(_a: &Path, _b: &Path) -> bool {
    false
}

/// Longest file name (bytes) an object may give its output files, leaving
/// room for the longest suffix (`.aag.json`) under the usual 255-byte
/// limit of file systems.
pub const MAX_FILE_STEM: usize = 240;

/// Checks the file names objects get in an output folder, given as
/// (object name, file stem) pairs: an error names the two objects whose
/// stems are equal (also when they differ only in case, which some file
/// systems do not tell apart) or an object whose stem is too long.
pub fn check_file_names(names: &[(&str, String)]) -> Result<()> {
    for (i, (object, stem)) in names.iter().enumerate() {
        if stem.len() > MAX_FILE_STEM {
            return Err(Error::InvalidData(crate::error::LabelsError::new(
                format!("objects[{i}].object"),
                format!(
                    "the object name is {} bytes long; its output file names must stay within {MAX_FILE_STEM}",
                    stem.len()
                ),
            )));
        }
        if let Some((other, _)) = names[..i]
            .iter()
            .find(|(_, s)| s.to_lowercase() == stem.to_lowercase())
        {
            return Err(Error::InvalidData(crate::error::LabelsError::new(
                format!("objects[{i}].object"),
                format!(
                    "objects `{other}` and `{object}` would both write the files `{stem}.*` (in file names every character but letters, digits and - _ . becomes _, and case may not count): rename one"
                ),
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_are_limited_and_skip_a_byte_order_mark() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f.json");
        std::fs::write(&p, "\u{feff}{}").unwrap();
        assert_eq!(read_text(&p).unwrap(), "{}");
        let e = read_bytes_limited(&p, 2).unwrap_err();
        assert!(e.to_string().contains("above the limit of 2 bytes"), "{e}");
        assert!(e.is_bad_input());
        let e = read_bytes(dir.path()).unwrap_err();
        assert!(e.to_string().contains("is a folder"), "{e}");
    }

    #[test]
    fn an_output_folder_is_replaced_whole() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("run");
        write_folder_atomic(&out, &[(out.join("a/x.txt"), b"1".to_vec())]).unwrap();
        write_folder_atomic(&out, &[(out.join("y.txt"), b"2".to_vec())]).unwrap();
        assert!(!out.join("a").exists(), "the old run's files are gone");
        assert_eq!(std::fs::read(out.join("y.txt")).unwrap(), b"2");
        assert!(out.join(OUTPUT_MARKER).is_file());
        let names: Vec<_> = list_folder(dir.path()).unwrap();
        assert_eq!(
            names,
            std::slice::from_ref(&out),
            "no staging folder is left"
        );
        // A stale staging folder of a dead process goes at the next write.
        let tag = staging_tag(out.file_name().unwrap());
        let stale = dir.path().join(format!("{tag}-999999999"));
        std::fs::create_dir(&stale).unwrap();
        write_folder_atomic(&out, &[]).unwrap();
        assert!(!stale.exists());
        // A file outside the folder is a bug, not the user's input.
        let e = write_folder_atomic(&out, &[(dir.path().join("z"), Vec::new())]).unwrap_err();
        assert!(!e.is_bad_input(), "{e}");
    }

    #[test]
    fn a_long_file_name_is_written_whole_without_a_longer_temporary_one() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(format!("{}.json", "n".repeat(250)));
        let tag = staging_tag(p.file_name().unwrap());
        let stale = dir.path().join(format!("{tag}-999999999-file"));
        std::fs::write(&stale, b"half").unwrap();
        write_atomic(&p, b"{}").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"{}");
        assert_eq!(list_folder(dir.path()).unwrap(), std::slice::from_ref(&p));
        let e = write_atomic(&p.join("below"), b"").unwrap_err().to_string();
        assert!(e.contains("is a file"), "{e}");
    }

    #[test]
    fn file_name_collisions_name_both_objects() {
        let names = [("a/b", "a_b".to_string()), ("A_B", "A_B".to_string())];
        let e = check_file_names(&names).unwrap_err().to_string();
        assert!(e.contains("`a/b`") && e.contains("`A_B`"), "{e}");
        assert!(check_file_names(&names[..1]).is_ok());
    }
}
