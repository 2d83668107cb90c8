//! SVG to PNG for `upright report --png`, by resvg with the system's fonts.

/// `svg` rendered at `scale` times its size, as PNG bytes.
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>, String> {
    let mut options = resvg::usvg::Options::default();
    let fonts = options.fontdb_mut();
    fonts.load_system_fonts();
    if fonts.is_empty() {
        return Err(
            "no fonts found on this system for the PNG's text; install one \
                    (Debian: fonts-dejavu-core) or write SVG files with --svg"
                .into(),
        );
    }
    // The plots ask for Helvetica, Arial or sans-serif: map sans-serif to a sans face this
    // system has (DejaVu Sans, Liberation Sans, ...), else to any face.
    let family = {
        let families: Vec<String> = fonts
            .faces()
            .flat_map(|f| f.families.iter().map(|(name, _)| name.clone()))
            .collect();
        families
            .iter()
            .find(|n| n.contains("Sans") && !n.contains("Mono"))
            .or_else(|| families.first())
            .cloned()
    };
    if let Some(family) = family {
        fonts.set_sans_serif_family(family);
    }
    let tree = resvg::usvg::Tree::from_str(svg, &options).map_err(|e| format!("SVG: {e}"))?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or("PNG size overflows")?;
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or("cannot allocate the PNG")?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| format!("PNG: {e}"))
}
