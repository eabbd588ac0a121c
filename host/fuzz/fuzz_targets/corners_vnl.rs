//! corners.vnl: any bytes (and any board from the first two bytes) give corners or an error.
#![no_main]
use obscura::detect::BoardSize;
use obscura::formats::corners_vnl::parse_vnl;
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let (board, rest) = match data {
        [w, h, rest @ ..] => (
            BoardSize::new(usize::from(*w % 12), usize::from(*h % 12)).ok(),
            rest,
        ),
        _ => (None, data),
    };
    let board = board.unwrap_or_else(|| BoardSize::new(9, 6).expect("9x6 is a board"));
    if let Ok(text) = std::str::from_utf8(rest)
        && let Ok(file) = parse_vnl(text, "fuzz.vnl".as_ref(), board)
    {
        for img in &file.images {
            if let Some(c) = &img.corners {
                assert_eq!(c.len(), board.corner_count());
            }
        }
    }
});
