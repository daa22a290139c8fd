//! Image frames for generated sequences: PNGs of one shade, in the colour
//! types and depths the datasets ship (8-bit RGB or gray, 16-bit depth).

/// A `width`×`height` PNG of `shade` in every sample: gray or RGB, 8 or 16 bits.
pub fn png(width: u32, height: u32, gray: bool, sixteen: bool, shade: u8) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut e = png::Encoder::new(&mut out, width, height);
        e.set_color(if gray {
            png::ColorType::Grayscale
        } else {
            png::ColorType::Rgb
        });
        e.set_depth(if sixteen {
            png::BitDepth::Sixteen
        } else {
            png::BitDepth::Eight
        });
        let mut w = e.write_header().expect("png header");
        let ch = if gray { 1 } else { 3 } * if sixteen { 2 } else { 1 };
        let data = vec![shade; (width * height) as usize * ch];
        w.write_image_data(&data).expect("png data");
    }
    out
}
