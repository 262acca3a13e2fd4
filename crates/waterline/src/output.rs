//! Turning read-back targets into PNG files a person can look at.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::gpu::readback::FloatImage;

pub use crate::picture::{srgb8, srgb8_to_linear};

/// The rgb of a float image as an sRGB PNG image, clamped, at 0 stops:
/// the default `Picture` (a scene's own is `picture_image`).
pub fn colour_image(image: &FloatImage) -> image::RgbImage {
    picture_image(image, &crate::picture::Picture::default())
}

/// The rgb of a float image of radiance as `picture` shows it, an sRGB
/// PNG image.
pub fn picture_image(image: &FloatImage, picture: &crate::picture::Picture) -> image::RgbImage {
    image::RgbImage::from_fn(image.width, image.height, |x, y| {
        let t = image.at(x, y);
        image::Rgb(picture.encode(glam::Vec3::new(t[0], t[1], t[2])))
    })
}

/// A distance channel (alpha) as grey levels on a log scale from 1 cm to
/// `sky`; texels at or beyond `sky` (nothing hit) are shown in blue.
pub fn distance_image(image: &FloatImage, sky: f32) -> image::RgbImage {
    let lo = 0.01f32.ln();
    let hi = sky.max(0.02).ln();
    image::RgbImage::from_fn(image.width, image.height, |x, y| {
        let d = image.at(x, y)[3];
        if d >= sky * 0.999 {
            image::Rgb([40, 70, 160])
        } else {
            let g = ((d.max(0.01).ln() - lo) / (hi - lo)).clamp(0.0, 1.0);
            let v = (255.0 * (1.0 - g)) as u8;
            image::Rgb([v, v, v])
        }
    })
}

/// A normal map as colours, `n * 0.5 + 0.5`.
pub fn normal_image(image: &FloatImage) -> image::RgbImage {
    image::RgbImage::from_fn(image.width, image.height, |x, y| {
        let n = image.at(x, y);
        let c = |v: f32| ((v * 0.5 + 0.5).clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
        image::Rgb([c(n[0]), c(n[1]), c(n[2])])
    })
}

/// The Fresnel table as a plot: reflectance (red) and transmittance (green)
/// against cos(alpha) from 0 (left) to 1 (right), 0 at the bottom, 1 at the top.
pub fn fresnel_plot(table: &FloatImage) -> image::RgbImage {
    let (w, h) = (table.width.max(2), 200u32);
    let mut img = image::RgbImage::from_pixel(w, h, image::Rgb([255, 255, 255]));
    for x in 0..table.width {
        let t = table.at(x, 0);
        for (value, colour) in [(t[0], [200, 30, 30]), (t[1], [30, 150, 30])] {
            let y = ((1.0 - value.clamp(0.0, 1.0)) * (h - 1) as f32).round() as u32;
            for dy in 0..2 {
                let yy = (y + dy).min(h - 1);
                img.put_pixel(x, yy, image::Rgb(colour));
            }
        }
    }
    img
}

/// The version of waterline that wrote a file (`waterline_version` in its JSON).
pub const WATERLINE_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Writes a PNG through a temporary file, so that a failed write never
/// leaves a partial image under the final name.
pub fn write_png(path: &Path, image: &image::RgbImage) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io { path: dir.to_path_buf(), source })?;
    }
    refuse_directory(path)?;
    let tmp = path.with_extension("png.partial");
    let written = image
        .save_with_format(&tmp, image::ImageFormat::Png)
        .map_err(|e| Error::input(&tmp, format!("cannot write PNG: {e}")))
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|source| Error::Io { path: path.to_path_buf(), source }));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// An output path that names an existing folder is refused before anything
/// is written beside it.
fn refuse_directory(path: &Path) -> Result<()> {
    if path.is_dir() {
        return Err(Error::input(path, "is a directory; name a file to write"));
    }
    Ok(())
}

/// A run's outputs, written under temporary names beside their final ones
/// and renamed into place together by `commit`, once the whole run has
/// succeeded. Dropped uncommitted (the run failed), it removes what it
/// wrote and the folders it made: a failed run leaves nothing new behind.
#[derive(Default)]
pub struct Staged {
    /// (temporary, final) paths.
    files: Vec<(PathBuf, PathBuf)>,
    /// Numbered files in one folder (an animation's frames), kept as their
    /// folder, their naming and their count, so that a run of any length
    /// holds the same few bytes for them.
    series: Vec<Series>,
    /// Folders it made, outermost first.
    made_dirs: Vec<PathBuf>,
    /// Inputs no output may replace, canonical.
    inputs: Vec<PathBuf>,
    committed: bool,
}

impl Staged {
    pub fn new() -> Staged {
        Staged::default()
    }

    /// Outputs that would replace one of `inputs` are refused.
    pub fn protecting(inputs: &[PathBuf]) -> Staged {
        let mut staged = Staged::new();
        staged.inputs = inputs.iter().filter_map(|p| std::fs::canonicalize(p).ok()).collect();
        staged
    }

    /// Stages `bytes` for `path`, making its folder if need be.
    pub fn write(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        let tmp = self.temporary(path)?;
        std::fs::write(&tmp, bytes).map_err(|source| Error::Io { path: tmp.clone(), source })?;
        self.files.push((tmp, path.to_path_buf()));
        Ok(())
    }

    /// Stages a PNG of `image` for `path`.
    pub fn png(&mut self, path: &Path, image: &image::RgbImage) -> Result<()> {
        let tmp = self.temporary(path)?;
        image
            .save_with_format(&tmp, image::ImageFormat::Png)
            .map_err(|e| Error::input(&tmp, format!("cannot write PNG: {e}")))?;
        self.files.push((tmp, path.to_path_buf()));
        Ok(())
    }

    /// Stages a file for `path` that the caller writes, and returns it open.
    pub fn create(&mut self, path: &Path) -> Result<std::fs::File> {
        let tmp = self.temporary(path)?;
        let file = std::fs::File::create(&tmp).map_err(|source| Error::Io { path: tmp.clone(), source })?;
        self.files.push((tmp, path.to_path_buf()));
        Ok(file)
    }

    /// Stages a PNG of `image` as file `index` of the numbered series
    /// `name(0)`, `name(1)`, ... in `dir`; files are staged in order, from 0.
    pub fn series_png(
        &mut self,
        dir: &Path,
        name: fn(usize) -> String,
        index: usize,
        image: &image::RgbImage,
    ) -> Result<()> {
        // A series is known by its folder and its first name.
        let first = name(0);
        let known = self.series.iter().position(|s| s.dir == dir && (s.name)(0) == first);
        let expected = known.map_or(0, |k| self.series[k].count);
        if index != expected {
            return Err(Error::InvalidParameter(format!(
                "{}: series file {index} staged out of order (next is {expected})",
                dir.join(name(index)).display()
            )));
        }
        let path = dir.join(name(index));
        let tmp = self.temporary(&path)?;
        let k = match known {
            Some(k) => k,
            None => {
                self.series.push(Series { dir: dir.to_path_buf(), name, count: 0, renamed: 0 });
                self.series.len() - 1
            }
        };
        // Counted before the write, so that a failed write is cleaned up too.
        self.series[k].count += 1;
        image
            .save_with_format(&tmp, image::ImageFormat::Png)
            .map_err(|e| Error::input(&tmp, format!("cannot write PNG: {e}")))
    }

    /// Renames every staged file to its final name. Should a rename fail,
    /// the files not yet renamed stay staged, and are removed when `self`
    /// drops.
    pub fn commit(mut self) -> Result<()> {
        while let Some((tmp, path)) = self.files.first() {
            std::fs::rename(tmp, path).map_err(|source| Error::Io { path: path.clone(), source })?;
            self.files.remove(0);
        }
        while let Some(series) = self.series.first_mut() {
            while series.renamed < series.count {
                let (tmp, path) = series.paths(series.renamed);
                std::fs::rename(&tmp, &path).map_err(|source| Error::Io { path: path.clone(), source })?;
                series.renamed += 1;
            }
            self.series.remove(0);
        }
        self.committed = true;
        Ok(())
    }

    /// A temporary name in `path`'s folder (made if missing), refusing a
    /// folder that is not one, and a `path` that is a folder.
    fn temporary(&mut self, path: &Path) -> Result<PathBuf> {
        refuse_directory(path)?;
        if let Ok(existing) = std::fs::canonicalize(path) {
            if self.inputs.contains(&existing) {
                return Err(Error::input(path, "an output may not replace an input of the run"));
            }
        }
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        if !dir.exists() {
            let mut missing = Vec::new();
            let mut d = dir;
            while !d.as_os_str().is_empty() && !d.exists() {
                missing.push(d.to_path_buf());
                d = d.parent().unwrap_or(Path::new(""));
            }
            std::fs::create_dir_all(dir).map_err(|source| Error::Io { path: dir.to_path_buf(), source })?;
            self.made_dirs.extend(missing.into_iter().rev());
        }
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        Ok(dir.join(format!(".{name}.{}.partial", std::process::id())))
    }
}

struct Series {
    dir: PathBuf,
    name: fn(usize) -> String,
    count: usize,
    /// How many `commit` has renamed into place.
    renamed: usize,
}

impl Series {
    /// File `i`'s (temporary, final) paths, named as `Staged::temporary` names them.
    fn paths(&self, i: usize) -> (PathBuf, PathBuf) {
        let name = (self.name)(i);
        (self.dir.join(format!(".{name}.{}.partial", std::process::id())), self.dir.join(name))
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        for (tmp, _) in &self.files {
            let _ = std::fs::remove_file(tmp);
        }
        for series in &self.series {
            for i in series.renamed..series.count {
                let _ = std::fs::remove_file(series.paths(i).0);
            }
        }
        for dir in self.made_dirs.iter().rev() {
            let _ = std::fs::remove_dir(dir);
        }
    }
}

/// The white gap between two images side by side, pixels.
pub const SIDE_BY_SIDE_GAP: u32 = 8;

/// Two images side by side with a small gap (the paper's Figure 7 layout).
pub fn side_by_side(left: &image::RgbImage, right: &image::RgbImage) -> image::RgbImage {
    let gap = SIDE_BY_SIDE_GAP;
    let w = left.width() + gap + right.width();
    let h = left.height().max(right.height());
    let mut out = image::RgbImage::from_pixel(w, h, image::Rgb([255, 255, 255]));
    image::imageops::overlay(&mut out, left, 0, 0);
    image::imageops::overlay(&mut out, right, (left.width() + gap) as i64, 0);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leftovers(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .expect("the test folder")
            .map(|e| e.expect("an entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_path_that_is_a_folder_is_refused_before_anything_is_written() {
        let dir = std::env::temp_dir().join(format!("waterline-output-folder-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("x.png")).expect("x.png as a folder");
        let mut staged = Staged::new();
        let e = staged.write(&dir.join("x.png"), b"png").expect_err("a folder is no file to write");
        assert!(e.to_string().contains("is a directory"), "{e}");
        assert!(write_png(&dir.join("x.png"), &image::RgbImage::new(1, 1)).is_err());
        drop(staged);
        assert_eq!(leftovers(&dir), ["x.png"]);
        std::fs::remove_dir_all(&dir).expect("clean up");
    }

    #[test]
    fn a_failed_commit_leaves_no_temporary_behind() {
        let dir = std::env::temp_dir().join(format!("waterline-output-commit-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("the test folder");
        let mut staged = Staged::new();
        staged.write(&dir.join("a.txt"), b"a").expect("staged");
        staged.write(&dir.join("x.png"), b"png").expect("staged");
        staged.write(&dir.join("z.txt"), b"z").expect("staged");
        // The final name becomes a folder, not empty, after staging: the
        // rename onto it fails.
        std::fs::create_dir_all(dir.join("x.png").join("inside")).expect("x.png as a folder");
        assert!(staged.commit().is_err());
        assert_eq!(leftovers(&dir), ["a.txt", "x.png"], "only what was renamed before the failure stays");
        std::fs::remove_dir_all(&dir).expect("clean up");
    }
}
