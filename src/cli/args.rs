//! Argument parsers the commands share.

/// `WIDTHxHEIGHT` (also `×` or `X`), each side 1 to 65535.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let err = || format!("'{s}' is not a size: use WIDTHxHEIGHT with whole numbers from 1 to 65535, e.g. 800x600");
    let (w, h) = s.split_once(['x', 'X', '×']).ok_or_else(err)?;
    let w: u32 = w.trim().parse().map_err(|_| err())?;
    let h: u32 = h.trim().parse().map_err(|_| err())?;
    if !(1..=65535).contains(&w) || !(1..=65535).contains(&h) {
        return Err(err());
    }
    Ok((w, h))
}
