//! The fields of a text row: separated by runs of space, comma, tab (and the
//! `\r` of a CRLF line end), at most [`MAX_COLS`] of them kept.

/// Most columns any reader accepts (EuRoC ground truth has 17).
pub(crate) const MAX_COLS: usize = 17;

#[inline]
pub(crate) fn is_sep(b: u8) -> bool {
    b == b' ' || b == b',' || b == b'\t' || b == b'\r'
}

/// Split a line into fields separated by runs of space, comma or tab. Fills
/// `out` with up to `MAX_COLS` fields and returns the total count (which may
/// exceed `MAX_COLS`, for the error message).
#[inline]
pub(crate) fn split_fields<'a>(line: &'a str, out: &mut [&'a str; MAX_COLS]) -> usize {
    let bytes = line.as_bytes();
    let mut n = 0;
    let mut i = 0;
    let len = bytes.len();
    while i < len {
        while i < len && is_sep(bytes[i]) {
            i += 1;
        }
        if i >= len {
            break;
        }
        let start = i;
        while i < len && !is_sep(bytes[i]) {
            i += 1;
        }
        if n < MAX_COLS {
            // Separators are ASCII, so these are char boundaries.
            out[n] = &line[start..i];
        }
        n += 1;
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_handles_mixed_separators() {
        let mut t = [""; MAX_COLS];
        let n = split_fields(" 1,2\t 3  4\r", &mut t);
        assert_eq!(n, 4);
        assert_eq!(&t[..4], &["1", "2", "3", "4"]);
    }
}
