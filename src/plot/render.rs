//! Rendering a figure to `<stem>.svg` and `<stem>.png`: both drawn in memory with the
//! embedded font, then each written whole or not at all.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::prelude::{
    BitMapBackend, DrawingArea, DrawingAreaErrorKind, DrawingBackend, IntoDrawingArea, SVGBackend,
    WHITE,
};
use plotters::style::FontStyle;

use super::style::SIZE;
use crate::api::io::write_atomic;
use crate::api::{Error, Result};

/// DejaVu Sans (see `assets/fonts/LICENSE-DejaVu.txt`): text of PNGs needs no system font.
const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// What a drawing step returns on backend `DB`.
pub(crate) type Drawn<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A figure that can draw itself on any plotters backend.
pub(crate) trait Figure {
    /// Draw the whole figure on `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB>;

    /// Size in pixels.
    fn size(&self) -> (u32, u32) {
        SIZE
    }
}

/// Register the embedded font as plotters' `sans-serif`, once.
fn register_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(Error::Numerical(
            "the embedded plot font does not parse".into(),
        ))
    }
}

/// `stem` with `.ext` appended (a stem may itself contain dots).
pub(crate) fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut s = OsString::from(stem.as_os_str());
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

fn drawing_failed<E: std::error::Error + Send + Sync>(
    path: &Path,
    e: DrawingAreaErrorKind<E>,
) -> Error {
    Error::Io {
        path: path.display().to_string(),
        message: format!("drawing the plot failed: {e}"),
    }
}

/// Draw `figure` as SVG text.
fn svg(figure: &impl Figure, path: &Path) -> Result<String> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, figure.size()).into_drawing_area();
        root.fill(&WHITE)
            .and_then(|_| figure.draw(&root))
            .and_then(|_| root.present())
            .map_err(|e| drawing_failed(path, e))?;
    }
    Ok(text)
}

/// Draw `figure` as PNG bytes.
fn png(figure: &impl Figure, path: &Path) -> Result<Vec<u8>> {
    let (w, h) = figure.size();
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE)
            .and_then(|_| figure.draw(&root))
            .and_then(|_| root.present())
            .map_err(|e| drawing_failed(path, e))?;
    }
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(&rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: format!("encoding the PNG failed: {e}"),
        })?;
    Ok(bytes)
}

/// Draw `figure` and write `<stem>.svg` and `<stem>.png`. Both are drawn before either is
/// written, and each is written whole or not at all.
pub(crate) fn write_figure(stem: &Path, figure: &impl Figure) -> Result<()> {
    register_font()?;
    let (svg_path, png_path) = (with_suffix(stem, "svg"), with_suffix(stem, "png"));
    let text = svg(figure, &svg_path)?;
    let bytes = png(figure, &png_path)?;
    write_atomic(&svg_path, text.as_bytes())?;
    write_atomic(&png_path, &bytes)
}

/// Draw `figure` in the format `path`'s extension names (`svg` or `png`, any case), to
/// be written there; another extension is bad input naming `origin` (the flag).
pub(crate) fn render_as(path: &Path, figure: &impl Figure, origin: &str) -> Result<Vec<u8>> {
    register_font()?;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some("svg") => Ok(svg(figure, path)?.into_bytes()),
        Some("png") => png(figure, path),
        _ => Err(bad_extension(path, origin)),
    }
}

/// The error of a figure path that is neither `.svg` nor `.png`.
pub(crate) fn bad_extension(path: &Path, origin: &str) -> Error {
    Error::input(
        origin,
        crate::api::Location::Whole,
        crate::api::InputKind::InvalidValue,
        format!(
            "found `{}`, expected a file name ending in .svg or .png",
            path.display()
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffix_keeps_dots_in_the_stem() {
        assert_eq!(
            with_suffix(Path::new("out/a.b"), "svg"),
            PathBuf::from("out/a.b.svg")
        );
    }

    #[test]
    fn embedded_font_registers() {
        register_font().unwrap();
        register_font().unwrap();
    }
}
