//! The text of a case file as editors save it (issue 16).
//!
//! Windows' Notepad writes UTF-8 with a byte-order mark, or UTF-16 ("Unicode")
//! with one, and CRLF line ends; Excel writes CSV with a UTF-8 byte-order
//! mark. The parsers read CRLF; this module reads the encodings, so that a
//! file saved on Windows gives the same case as the same text saved on Linux.

use std::io::{Error, ErrorKind};

const UTF8_BOM: &[u8] = &[0xEF, 0xBB, 0xBF];
const UTF16_LE_BOM: &[u8] = &[0xFF, 0xFE];
const UTF16_BE_BOM: &[u8] = &[0xFE, 0xFF];

/// The text of a file's bytes: UTF-8 (its byte-order mark dropped), or
/// UTF-16 little- or big-endian with its byte-order mark. Anything else
/// (say a Windows-1252 file with an accented letter) is refused with the
/// first byte that is not UTF-8 and what to do about it.
pub fn decode(bytes: Vec<u8>) -> Result<String, Error> {
    if let Some(rest) = bytes.strip_prefix(UTF16_LE_BOM) {
        return utf16(rest, u16::from_le_bytes, "little-endian");
    }
    if let Some(rest) = bytes.strip_prefix(UTF16_BE_BOM) {
        return utf16(rest, u16::from_be_bytes, "big-endian");
    }
    let bytes = match bytes.strip_prefix(UTF8_BOM) {
        Some(rest) => rest.to_vec(),
        None => bytes,
    };
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        Error::new(
            ErrorKind::InvalidData,
            format!(
                "the text is not UTF-8 (byte {} is 0x{:02X}): save the file as UTF-8 \
                 (in Notepad: File, Save as, Encoding: UTF-8)",
                at + 1,
                e.as_bytes()[at]
            ),
        )
    })
}

fn utf16(bytes: &[u8], unit: fn([u8; 2]) -> u16, order: &str) -> Result<String, Error> {
    if !bytes.len().is_multiple_of(2) {
        return Err(Error::new(
            ErrorKind::InvalidData,
            format!("the text is UTF-16 ({order}) but has an odd number of bytes: the file is cut short"),
        ));
    }
    let units: Vec<u16> = bytes.chunks_exact(2).map(|p| unit([p[0], p[1]])).collect();
    String::from_utf16(&units).map_err(|_| {
        Error::new(
            ErrorKind::InvalidData,
            format!("the text is UTF-16 ({order}) with an unpaired surrogate: save the file as UTF-8"),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "title = \"Überholunfall\"\r\nunits = \"metric\"\r\n";

    #[test]
    fn every_way_notepad_saves_gives_the_same_text() {
        let plain = TEXT.as_bytes().to_vec();
        let with_bom = [UTF8_BOM, TEXT.as_bytes()].concat();
        let le: Vec<u8> = UTF16_LE_BOM
            .iter()
            .copied()
            .chain(TEXT.encode_utf16().flat_map(u16::to_le_bytes))
            .collect();
        let be: Vec<u8> = UTF16_BE_BOM
            .iter()
            .copied()
            .chain(TEXT.encode_utf16().flat_map(u16::to_be_bytes))
            .collect();
        for bytes in [plain, with_bom, le, be] {
            assert_eq!(decode(bytes).unwrap(), TEXT);
        }
    }

    #[test]
    fn a_file_that_is_not_utf8_is_refused_with_where_and_what_to_do() {
        // "Ü" in Windows-1252 is the single byte 0xDC.
        let e = decode(b"title = \"\xDCberholunfall\"".to_vec()).unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("byte 10 is 0xDC") && m.contains("save the file as UTF-8"),
            "{m}"
        );
        let cut = [UTF16_LE_BOM, &[0x41]].concat();
        assert!(decode(cut).unwrap_err().to_string().contains("odd number of bytes"));
    }
}
