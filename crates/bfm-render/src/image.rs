//! RGB images and their PNG encoding.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use crate::color::Rgb;
use crate::error::RenderError;

/// Largest accepted width or height, in pixels.
pub const MAX_DIMENSION: u32 = 1 << 14;

/// Largest accepted number of pixels of an image, and of samples of a supersampled tile.
pub const MAX_PIXELS: u64 = 1 << 26;

/// An 8-bit RGB image, rows top to bottom, pixels left to right.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    width: u32,
    height: u32,
    data: Vec<u8>,
}

impl Image {
    /// A `width × height` image filled with `color`. Both sides must be in
    /// `1..=`[`MAX_DIMENSION`], the area at most [`MAX_PIXELS`].
    pub fn new(width: u32, height: u32, color: Rgb) -> Result<Self, RenderError> {
        check_dimensions("image", width, height, 1)?;
        let data = color.repeat(width as usize * height as usize);
        Ok(Self {
            width,
            height,
            data,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The color at column `x`, row `y` (row 0 at the top), `None` outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> Option<Rgb> {
        let i = self.index(x, y)?;
        Some([self.data[i], self.data[i + 1], self.data[i + 2]])
    }

    /// Sets the color at column `x`, row `y`; returns `false` (and does nothing) outside
    /// the image.
    pub fn set_pixel(&mut self, x: u32, y: u32, color: Rgb) -> bool {
        match self.index(x, y) {
            Some(i) => {
                self.data[i..i + 3].copy_from_slice(&color);
                true
            }
            None => false,
        }
    }

    /// The pixels as `width × height × 3` bytes, row-major RGB.
    pub fn as_bytes(&self) -> &[u8] {
        &self.data
    }

    /// Number of pixels whose color differs from `color`.
    pub fn count_not(&self, color: Rgb) -> usize {
        self.data.chunks_exact(3).filter(|p| *p != color).count()
    }

    /// Encodes the image as an 8-bit RGB PNG into `out`.
    pub fn encode_png(&self, out: impl Write) -> Result<(), png::EncodingError> {
        let mut encoder = png::Encoder::new(out, self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(&self.data)?;
        writer.finish()
    }

    /// Writes the image as an 8-bit RGB PNG file; errors name the file.
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), RenderError> {
        let path = path.as_ref();
        let io_error = |source| RenderError::Io {
            path: path.to_path_buf(),
            source,
        };
        let mut out = BufWriter::new(File::create(path).map_err(io_error)?);
        self.encode_png(&mut out)
            .map_err(|source| RenderError::Png {
                path: path.to_path_buf(),
                source,
            })?;
        out.flush().map_err(io_error)
    }

    /// Mutable access to the bytes of row `y`, columns `x0..x0 + len`.
    pub(crate) fn row_mut(&mut self, x0: u32, y: u32, len: u32) -> &mut [u8] {
        let start = 3 * (y as usize * self.width as usize + x0 as usize);
        &mut self.data[start..start + 3 * len as usize]
    }

    fn index(&self, x: u32, y: u32) -> Option<usize> {
        (x < self.width && y < self.height)
            .then(|| 3 * (y as usize * self.width as usize + x as usize))
    }
}

/// Checks that `width × height` is a renderable size, `samples_per_pixel` times over.
pub(crate) fn check_dimensions(
    what: &str,
    width: u32,
    height: u32,
    samples_per_pixel: u32,
) -> Result<(), RenderError> {
    if !((1..=MAX_DIMENSION).contains(&width) && (1..=MAX_DIMENSION).contains(&height)) {
        return Err(RenderError::InvalidSize(format!(
            "{what} of {width}x{height} pixels: each side must be in 1..={MAX_DIMENSION}"
        )));
    }
    let samples = u64::from(width) * u64::from(height) * u64::from(samples_per_pixel);
    if samples > MAX_PIXELS {
        return Err(RenderError::InvalidSize(format!(
            "{what} of {width}x{height} pixels with {samples_per_pixel} samples each: \
             more than {MAX_PIXELS} samples"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixels_and_bounds() {
        let mut image = Image::new(3, 2, [255; 3]).unwrap();
        assert!(image.set_pixel(2, 1, [1, 2, 3]));
        assert!(!image.set_pixel(3, 0, [1, 2, 3]));
        assert_eq!(image.pixel(2, 1), Some([1, 2, 3]));
        assert_eq!(image.pixel(0, 2), None);
        assert_eq!(&image.as_bytes()[15..18], &[1, 2, 3]);
        assert_eq!(image.count_not([255; 3]), 1);
        assert!(Image::new(0, 5, [0; 3]).is_err());
        assert!(Image::new(5, MAX_DIMENSION + 1, [0; 3]).is_err());
        assert!(Image::new(MAX_DIMENSION, MAX_DIMENSION, [0; 3]).is_err());
        assert!(check_dimensions("tile", 4096, 4096, 4).is_ok());
        assert!(check_dimensions("tile", 4096, 4096, 16).is_err());
    }

    #[test]
    fn write_png_names_the_file_on_error() {
        let image = Image::new(2, 2, [0; 3]).unwrap();
        let path = std::env::temp_dir().join("bfm-render-no-such-dir/x/out.png");
        let err = image.write_png(&path).unwrap_err();
        assert!(matches!(err, RenderError::Io { .. }));
        assert!(
            err.to_string().contains("bfm-render-no-such-dir/x/out.png"),
            "{err}"
        );
    }
}
