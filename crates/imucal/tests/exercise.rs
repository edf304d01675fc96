//! Each student's exercise data pinned byte for byte, so that a native and a wasm32 build
//! (`make test-node` runs these tests in Node) are seen to give every student the same
//! `.bin` and `.params` (the whole IMU's `.csv`) on every machine; and the `.bin` laid out
//! as the course's own files.
#![allow(clippy::unwrap_used, clippy::panic)]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

mod common;

use imucal::exercise::{builtin, json::Json, student_data, Exercise};

/// FNV-1a (64 bits) over bytes: a fixed, documented hash.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

fn exercise(id: &str) -> Exercise {
    let tree: Json = serde_json::from_str(builtin(id).unwrap()).unwrap();
    Exercise::from_json(&tree).unwrap()
}

#[test]
fn each_students_data_has_pinned_bytes() {
    // (exercise, student, length of the .bin, FNV-1a of the .bin, FNV-1a of the .params)
    let pinned: [(&str, &str, usize, u64, u64); 5] = [
        ("acc-basic", "2024001", 240_016, 0xc4d5_481b_b811_01f5, 0xba2b_82b1_1de9_fe63),
        ("acc-g", "2024001", 240_016, 0xfb67_7eee_f18d_ef06, 0x5a25_d390_12a5_c3f9),
        ("mag-design", "2024001", 2_896, 0xcf4c_775e_db4e_1a27, 0x069c_1831_fdce_8c84),
        ("acc-basic", "学生7", 240_016, 0x0cac_d60c_0395_b044, 0x9b48_b62f_6965_f685),
        // The whole IMU: a .csv, and no .params (FNV-1a of no bytes is the offset basis).
        ("gyro-basic", "2024001", 523_265, 0x7265_e396_a958_ca98, 0xcbf2_9ce4_8422_2325),
    ];
    let mut got = Vec::new();
    for (id, student, ..) in pinned {
        let data = student_data(&exercise(id), student).unwrap();
        got.push((id, student, data.bin.len(), fnv1a(&data.bin), fnv1a(data.params.as_bytes())));
    }
    assert_eq!(got, pinned, "{got:#x?}");
}

#[test]
fn the_bin_is_laid_out_as_the_course_files() {
    for (id, course, fields) in [("acc-basic", "e_acc1_A.bin", 6u8), ("mag-design", "e3_m_A.bin", 3)] {
        let bin = student_data(&exercise(id), "2024001").unwrap().bin;
        // The course data README's MWLOGV01 header: magic, uint32 clock, uint8 fields,
        // uint8 type (2: single), uint16 bytes per record; records back to back.
        assert_eq!(&bin[..8], b"MWLOGV01");
        assert_eq!((bin[12], bin[13]), (fields, 2));
        let record = u16::from_le_bytes([bin[14], bin[15]]) as usize;
        assert_eq!(record, 4 * fields as usize);
        assert_eq!((bin.len() - 16) % record, 0);
        // The course's own file has the same layout bytes (fields, type, record size).
        match common::course_file(course) {
            Some(theirs) => assert_eq!(bin[12..16], theirs[12..16], "{course}"),
            None => {
                common::warn(&format!("course data absent: the header of {id} not compared with {course}"))
            }
        }
    }
}
