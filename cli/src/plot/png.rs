//! PNG encoding of a [`Canvas`] (8-bit RGB) with the `png` crate; the
//! settings are fixed, so the same canvas always gives the same bytes.

use super::canvas::Canvas;

/// Encodes `canvas` as PNG bytes.
///
/// # Errors
/// A message from the encoder (not expected for a valid canvas).
pub fn encode(canvas: &Canvas) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, canvas.width as u32, canvas.height as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Balanced);
        enc.set_filter(png::Filter::Sub);
        let mut writer = enc.write_header().map_err(|e| e.to_string())?;
        writer
            .write_image_data(&canvas.rgb)
            .map_err(|e| e.to_string())?;
        writer.finish().map_err(|e| e.to_string())?;
    }
    Ok(out)
}
