//! Write-then-read round trips and hand-written files of every supported variant.

mod common;

use bfm_io::{
    correspondence, npy, obj, off, ply, read_map, read_mesh, read_npy, read_vts, write_map,
    write_mesh, write_npy, write_ply, write_vts, DenseMatrix, IndexBase, NpyDtype, PlyEncoding,
    PointMap, TriMesh,
};
use common::{npy_file, unit_square, wavy_grid};

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("bfm-io-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn faces(mesh: &TriMesh) -> Vec<[u32; 3]> {
    mesh.faces().to_vec()
}

#[test]
fn off_round_trip_is_exact() {
    let mesh = wavy_grid(9);
    let mut text = Vec::new();
    off::write(&mut text, &mesh).unwrap();
    assert!(text.starts_with(b"OFF\n81 128 0\n"));
    assert_eq!(off::read(text.as_slice()).unwrap(), mesh);
}

#[test]
fn obj_round_trip_is_exact() {
    let mesh = wavy_grid(6);
    let mut text = Vec::new();
    obj::write(&mut text, &mesh).unwrap();
    assert_eq!(obj::parse(&text).unwrap(), mesh);
}

#[test]
fn ply_round_trips_in_every_encoding() {
    let mesh = wavy_grid(7);
    let colors: Vec<[u8; 3]> = (0..mesh.n_vertices() as u8)
        .map(|i| [i, 255 - i, 7])
        .collect();
    for encoding in [
        PlyEncoding::Ascii,
        PlyEncoding::BinaryLittleEndian,
        PlyEncoding::BinaryBigEndian,
    ] {
        for with_colors in [None, Some(colors.as_slice())] {
            let mut bytes = Vec::new();
            ply::write(&mut bytes, &mesh, with_colors, encoding).unwrap();
            let header = String::from_utf8_lossy(&bytes[..200]).into_owned();
            assert_eq!(header.contains("property uchar red"), with_colors.is_some());
            assert_eq!(ply::parse(&bytes).unwrap(), mesh, "{encoding:?}");
        }
    }
}

#[test]
fn ply_rejects_wrong_color_count() {
    let mesh = unit_square();
    let err = ply::write(Vec::new(), &mesh, Some(&[[0, 0, 0]]), PlyEncoding::Ascii).unwrap_err();
    assert_eq!(
        err.to_string(),
        "<input>: vertex colors has 1 entries, expected 4"
    );
}

/// A big endian file as another program would write it: float coordinates, an extra
/// vertex property, `vertex_index` as int list with uchar count, a quad, and an
/// extra element.
#[test]
fn reads_hand_made_big_endian_ply() {
    let mut bytes = b"ply\r\nformat binary_big_endian 1.0\r\ncomment hand made\r\n\
        element vertex 4\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n\
        property uchar flags\r\nelement face 1\r\nproperty list uchar int vertex_index\r\n\
        property ushort material\r\nelement edge 1\r\nproperty int vertex1\r\n\
        property int vertex2\r\nend_header\r\n"
        .to_vec();
    for [x, y] in [[0.0f32, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] {
        for c in [x, y, 0.25] {
            bytes.extend(c.to_be_bytes());
        }
        bytes.push(9);
    }
    bytes.push(4);
    for i in [0i32, 1, 2, 3] {
        bytes.extend(i.to_be_bytes());
    }
    bytes.extend(7u16.to_be_bytes());
    bytes.extend(0i32.to_be_bytes());
    bytes.extend(2i32.to_be_bytes());
    let mesh = ply::parse(&bytes).unwrap();
    assert_eq!(faces(&mesh), vec![[0, 1, 2], [0, 2, 3]]);
    assert_eq!(mesh.vertices()[2].coords.as_slice(), &[1.0, 1.0, 0.25]);
}

#[test]
fn reads_hand_made_ascii_ply() {
    let text = "ply\nformat ascii 1.0\nelement vertex 5\nproperty double x\n\
        property double y\nproperty double z\nproperty uchar red\n\
        element face 2\nproperty list uint8 uint16 vertex_indices\nend_header\n\
        0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 4\n\n2 2 2e-1 5\n4 0 1 2 3\n3 2 4 3\n";
    let mesh = ply::parse(text.as_bytes()).unwrap();
    assert_eq!(faces(&mesh), vec![[0, 1, 2], [0, 2, 3], [2, 4, 3]]);
    assert_eq!(mesh.vertices()[4].z, 0.2);
}

#[test]
fn reads_off_variants() {
    let square = unit_square();
    let variants = [
        // Counts on the keyword line, comments, blank lines, CRLF.
        "OFF 4 2 0\r\n# comment\r\n\r\n0 0 0\r\n1 0 0 # x\r\n1 1 0\r\n0 1 0\r\n3 0 1 2\r\n3 0 2 3\r\n",
        // Per-vertex colors, per-face colors.
        "COFF\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n0 1 0 1 1 1 1\n\
         3 0 1 2 1 0 0\n3 0 2 3 0.5 0.5 0.5 1\n",
        // Normals and colors, a quad face.
        "CNOFF\n4 1 0\n0 0 0 0 0 1 1 0 0\n1 0 0 0 0 1 0 1 0\n1 1 0 0 0 1 0 0 1\n\
         0 1 0 0 0 1 1 1 1\n4 0 1 2 3\n",
        // Normals only; no edge count.
        "NOFF\n4 2\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n3 0 2 3\n",
        // No keyword at all.
        "4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
    ];
    for text in variants {
        assert_eq!(off::parse(text.as_bytes()).unwrap(), square, "{text}");
    }
}

#[test]
fn reads_obj_variants() {
    let text = "# square\nmtllib none.mtl\no square\nv 0 0 0\nv 1 0 0 1.0\nv 1 1 0 0.1 0.2 0.3\n\
        vt 0 0\nvn 0 0 1\ng top\nusemtl m\ns off\nv 0 1 0\nf 1/1/1 2/1/1 -2/1/1 -1//1\nl 1 2\n";
    assert_eq!(obj::parse(text.as_bytes()).unwrap(), unit_square());
}

#[test]
fn obj_keeps_file_vertex_order() {
    // Faces use vertices in another order than defined, and vertex 5 is unused.
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 9 9 9\nf 4 3 1\nf 3 2 1\n";
    let mesh = obj::parse(text.as_bytes()).unwrap();
    assert_eq!(mesh.n_vertices(), 5);
    assert_eq!(mesh.vertices()[4].x, 9.0);
    assert_eq!(faces(&mesh), vec![[3, 2, 0], [2, 1, 0]]);
}

#[test]
fn correspondences_round_trip_in_both_bases() {
    let map = PointMap::new(vec![4, 0, 0, 17, 3], 18).unwrap();
    for base in [IndexBase::Zero, IndexBase::One] {
        let mut text = Vec::new();
        correspondence::write(&mut text, &map, base).unwrap();
        assert_eq!(correspondence::parse(&text, base, Some(18)).unwrap(), map);
    }
    let mut text = Vec::new();
    correspondence::write(&mut text, &map, IndexBase::One).unwrap();
    assert_eq!(text, b"5\n1\n1\n18\n4\n");
}

#[test]
fn path_functions_choose_format_by_extension() {
    let dir = temp_dir("paths");
    let mesh = wavy_grid(5);
    for name in ["m.off", "m.OFF", "m.ply", "m.obj"] {
        write_mesh(dir.join(name), &mesh).unwrap();
        assert_eq!(read_mesh(dir.join(name)).unwrap(), mesh, "{name}");
    }
    let off_text = std::fs::read(dir.join("m.off")).unwrap();
    assert!(off_text.starts_with(b"OFF\n"));
    let ply_bytes = std::fs::read(dir.join("m.ply")).unwrap();
    assert!(ply_bytes.starts_with(b"ply\nformat binary_little_endian 1.0\n"));
    write_ply(
        dir.join("c.ply"),
        &mesh,
        Some(&[[1, 2, 3]; 25]),
        PlyEncoding::Ascii,
    )
    .unwrap();
    assert_eq!(read_mesh(dir.join("c.ply")).unwrap(), mesh);

    let map = PointMap::new(vec![2, 0, 1], 4).unwrap();
    write_map(dir.join("a.map"), &map).unwrap();
    assert_eq!(std::fs::read(dir.join("a.map")).unwrap(), b"2\n0\n1\n");
    assert_eq!(
        read_map(dir.join("a.map"), IndexBase::Zero, Some(4)).unwrap(),
        map
    );
    // Without the target's size, the smallest target that holds the entries.
    let read = read_map(dir.join("a.map"), IndexBase::Zero, None).unwrap();
    assert_eq!((read.as_slice(), read.n_target()), (&[2, 0, 1][..], 3));
    write_vts(dir.join("a.vts"), &map).unwrap();
    assert_eq!(std::fs::read(dir.join("a.vts")).unwrap(), b"3\n1\n2\n");
    assert_eq!(read_vts(dir.join("a.vts"), Some(4)).unwrap(), map);

    let m = DenseMatrix::from_row_major(2, 3, vec![1.0, -2.5, 3.0, 1e-300, 0.1, 7.0]).unwrap();
    write_npy(dir.join("m.npy"), &m, NpyDtype::F64).unwrap();
    assert_eq!(read_npy(dir.join("m.npy")).unwrap(), m);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn npy_round_trips_f64_exactly_and_f32_rounded() {
    let data: Vec<f64> = (0..12).map(|i| (f64::from(i) * 0.37).sin() * 1e3).collect();
    let m = DenseMatrix::from_row_major(4, 3, data.clone()).unwrap();
    let mut bytes = Vec::new();
    npy::write(&mut bytes, &m, NpyDtype::F64).unwrap();
    assert_eq!(
        bytes.len(),
        128 + 12 * 8,
        "data starts at a 64-byte boundary"
    );
    assert!(String::from_utf8_lossy(&bytes[10..128])
        .starts_with("{'descr': '<f8', 'fortran_order': False, 'shape': (4, 3), }"));
    assert_eq!(npy::parse(&bytes).unwrap(), m);

    let mut bytes = Vec::new();
    npy::write(&mut bytes, &m, NpyDtype::F32).unwrap();
    let back = npy::parse(&bytes).unwrap();
    assert_eq!((back.rows(), back.cols()), (4, 3));
    for (a, b) in back.data().iter().zip(&data) {
        assert_eq!(*a, f64::from(*b as f32));
    }
    assert_eq!(back.get(3, 2), Some(f64::from(data[11] as f32)));
    assert_eq!(back.row(1).unwrap().len(), 3);
    assert_eq!(back.get(4, 0), None);
}

#[test]
fn npy_reads_fortran_order_big_endian_and_1d() {
    // [[1, 2, 3], [4, 5, 6]] stored column by column as big endian f4.
    let data: Vec<u8> = [1.0f32, 4.0, 2.0, 5.0, 3.0, 6.0]
        .iter()
        .flat_map(|x| x.to_be_bytes())
        .collect();
    let dict = "{\"descr\": \">f4\", \"fortran_order\": True, \"shape\": (2, 3)}   \n";
    let m = npy::parse(&npy_file(2, dict, &data)).unwrap();
    assert_eq!(m.data(), &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    assert_eq!((m.rows(), m.cols()), (2, 3));

    let data: Vec<u8> = [0.5f64, 1.5].iter().flat_map(|x| x.to_le_bytes()).collect();
    let dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }\n";
    let v = npy::parse(&npy_file(1, dict, &data)).unwrap();
    assert_eq!((v.rows(), v.cols(), v.data()), (2, 1, &[0.5, 1.5][..]));
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

    /// Any cloud (finite coordinates of any magnitude) reads back bit for bit from every
    /// shape format, in file order, and the mesh readers refuse it naming what it is.
    #[test]
    fn clouds_round_trip_through_every_shape_format(
        coords in proptest::collection::vec(
            proptest::array::uniform3(proptest::num::f64::NORMAL | proptest::num::f64::ZERO),
            1..40,
        ),
        exponent in -300i32..300,
    ) {
        let scale = 2f64.powi(exponent);
        let points = coords
            .iter()
            .map(|c| bfm_mesh::Point3::new(c[0], c[1], c[2]) * scale)
            .filter(|p| p.iter().all(|x| x.abs() <= bfm_mesh::MAX_COORDINATE))
            .collect::<Vec<_>>();
        proptest::prop_assume!(!points.is_empty());
        let cloud = bfm_io::Shape::Cloud(bfm_io::PointCloud::new(points).unwrap());
        let dir = temp_dir("cloud-prop");
        for name in ["c.ply", "c.obj", "c.off", "c.xyz", "c.pts", "c.npy"] {
            let path = dir.join(name);
            bfm_io::write_shape(&path, &cloud).unwrap();
            proptest::prop_assert_eq!(&bfm_io::read_shape(&path).unwrap(), &cloud, "{}", name);
            if !name.ends_with("xyz") && !name.ends_with("pts") && !name.ends_with("npy") {
                let message = read_mesh(&path).unwrap_err().to_string();
                proptest::prop_assert!(message.contains("no faces: a point cloud"), "{}", message);
            }
        }
        for encoding in [PlyEncoding::Ascii, PlyEncoding::BinaryBigEndian] {
            let mut bytes = Vec::new();
            ply::write_shape(&mut bytes, &cloud, None, encoding).unwrap();
            proptest::prop_assert_eq!(&ply::parse_shape(&bytes).unwrap(), &cloud);
        }
    }
}

#[test]
fn a_mesh_is_not_written_to_a_point_format() {
    let dir = temp_dir("mesh-as-points");
    let mesh = bfm_io::Shape::Mesh(unit_square());
    for name in ["m.xyz", "m.npy"] {
        let e = bfm_io::write_shape(dir.join(name), &mesh).unwrap_err();
        assert!(e.to_string().contains("a mesh would lose its faces"), "{e}");
    }
    bfm_io::write_shape(dir.join("m.ply"), &mesh).unwrap();
    assert_eq!(bfm_io::read_shape(dir.join("m.ply")).unwrap(), mesh);
    let e = read_mesh(dir.join("m.xyz")).unwrap_err();
    assert!(e.to_string().contains("is a point-cloud format"), "{e}");
}
