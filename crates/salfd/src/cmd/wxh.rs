//! Parsing of `WxH` arguments (plate sizes, image sizes).

use std::ops::RangeInclusive;

/// Why a `WxH` argument was refused.
pub enum WxhError {
    /// Not two whole numbers joined by `x`.
    Malformed,
    /// A number outside the allowed range.
    OutOfRange,
}

/// Parses `WxH` (or `WXH`, spaces allowed around the numbers) with both numbers in `range`.
pub fn parse_wxh(text: &str, range: RangeInclusive<u32>) -> Result<(u32, u32), WxhError> {
    let (a, b) = text.split_once(['x', 'X']).ok_or(WxhError::Malformed)?;
    let a: u32 = a.trim().parse().map_err(|_| WxhError::Malformed)?;
    let b: u32 = b.trim().parse().map_err(|_| WxhError::Malformed)?;
    if range.contains(&a) && range.contains(&b) {
        Ok((a, b))
    } else {
        Err(WxhError::OutOfRange)
    }
}
