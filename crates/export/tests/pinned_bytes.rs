//! The writers' bytes for a few models, pinned: the digests were taken from the IFC, glTF and SVG
//! writers as they were before their searches were indexed (issue 16), so any change of output,
//! however small, fails here. A change meant to alter a file updates the digests (the failure
//! prints the new ones).

use spacewise_export::ifc::{write, IfcOptions};
use spacewise_model::Model;
use spacewise_synth::large::{campus, grid, CampusOptions, GridOptions};
use spacewise_synth::{reference, Difficulty, SynthOptions};

/// FNV-1a, 64 bits: a digest of the file that needs no crate.
fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

fn models() -> Vec<(&'static str, Model)> {
    vec![
        (
            "synth 21 medium, rotated",
            reference(&SynthOptions::for_difficulty(21, Difficulty::Medium)),
        ),
        (
            "synth 22 hard, georeferenced",
            reference(&SynthOptions::for_difficulty(22, Difficulty::Hard)),
        ),
        (
            "synth 7 split, L-shaped rooms",
            reference(&SynthOptions {
                seed: 7,
                layout: spacewise_synth::LayoutKind::Split,
                rooms: 14,
                ..SynthOptions::default()
            }),
        ),
        (
            "grid 6 x 5 in 0.6 m panels, staggered",
            grid(&GridOptions {
                nx: 6,
                ny: 5,
                module: 0.6,
                stagger: true,
                ..GridOptions::default()
            }),
        ),
        (
            "campus of 2 x 2 buildings of 4 x 3 rooms",
            campus(&CampusOptions::small()),
        ),
    ]
}

#[test]
fn ifc_bytes_are_those_of_the_writer_before_indexing() {
    let want: [(usize, u64); 5] = [
        (111458, 0xda5eb0f1291143a2),
        (72799, 0xac7d90b15f3d0637),
        (126171, 0xa06af3ba6c15653a),
        (1401515, 0x446f7de2e1b7ecb0),
        (2694792, 0x4251ef0174141445),
    ];
    let opts = IfcOptions {
        timestamp: "2026-12-14T00:00:00".into(),
        ..IfcOptions::default()
    };
    let (got, listing) = digests(|m| {
        let t = write(m, &opts);
        assert!(t.contains("IFCRELCONNECTSPATHELEMENTS"), "has joins");
        assert!(t.contains("IFCRELSPACEBOUNDARY"), "has boundaries");
        t.into_bytes()
    });
    assert_eq!(got, want, "new digests:\n{listing}");
}

/// The digests of one writer's output for [`models`], with a listing to paste when they change.
fn digests(write: impl Fn(&Model) -> Vec<u8>) -> (Vec<(usize, u64)>, String) {
    let got: Vec<(usize, u64)> = models()
        .iter()
        .map(|(_, m)| {
            let b = write(m);
            (b.len(), fnv(&b))
        })
        .collect();
    let listing: Vec<String> = got
        .iter()
        .map(|(n, h)| format!("({n}, {h:#018x}),"))
        .collect();
    (got, listing.join("\n"))
}

#[test]
fn glb_bytes_are_those_of_the_writer_before_indexing() {
    let want: [(usize, u64); 5] = [
        (79400, 0x14b4c4f0d996cdbe),
        (51388, 0x5de91eccebf9e941),
        (85080, 0xa2de77076859b589),
        (867636, 0xf6c3b5086263806c),
        (1653960, 0xf65ac9054400364b),
    ];
    let (got, listing) = digests(spacewise_export::glb::write);
    assert_eq!(got, want, "new digests:\n{listing}");
}

#[test]
fn svg_bytes_are_those_of_the_writer_before_indexing() {
    let want: [(usize, u64); 5] = [
        (16604, 0xf2118d7909142ef4),
        (10360, 0x38370a60f69cb8cb),
        (17584, 0x58691072a897abbc),
        (157194, 0x3a42caa744439488),
        (302591, 0x89073e5c877180b8),
    ];
    let (got, listing) = digests(|m| spacewise_export::svg::plan(m, None, 0).into_bytes());
    assert_eq!(got, want, "new digests:\n{listing}");
}
