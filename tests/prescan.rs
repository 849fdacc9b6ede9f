//! The first passes made while a cloud is read (`spacewise_pipeline::prescan`) change nothing:
//! a building read from LAZ and from text with a prescan gives the model read without one,
//! also when the sanitizer drops points and when the reader thins what it handed on.

mod scratch;
use scratch::Scratch;
use spacewise_cloud::{text, ClassMap, PointCloud, ReadOptions, Role};
use spacewise_pipeline::prescan::Prescan;
use spacewise_pipeline::{reconstruct_building, reconstruct_building_prescanned, Config, Input};
use spacewise_synth::{generate, SynthOptions};

/// The model and warnings with the prescan of `cloud`'s read, those without, and whether the
/// prescan covered the cloud.
type Made = (spacewise_model::Model, Vec<String>);
fn both(cloud: &PointCloud, pre: Prescan) -> (Made, Made, bool) {
    let covered = pre.covers(cloud.len());
    let input = Input {
        semantic: cloud.view(),
        spaces: None,
        adjacency: None,
    };
    let cfg = Config::default();
    let fed = reconstruct_building_prescanned(&input, &cfg, &mut |_| {}, Some(pre)).unwrap();
    let plain = reconstruct_building(&input, &cfg).unwrap();
    (
        (fed.model, fed.diagnostics.warnings),
        (plain.model, plain.diagnostics.warnings),
        covered,
    )
}

fn building(far_point: bool) -> PointCloud {
    let mut c = generate(&SynthOptions {
        seed: 12,
        points: 300_000,
        ..SynthOptions::default()
    })
    .cloud;
    if far_point {
        // Dropped by the sanitizer (sanitize.extent): the prescan's split is not the clean
        // cloud's then, and its chunks' bounds send that chunk to the point-by-point check.
        c.push(
            [1e5, 3.0, 1.0],
            spacewise_cloud::Class::Wall,
            spacewise_cloud::NO_SPACE,
        );
    }
    c
}

#[test]
fn a_laz_file_read_with_a_prescan_gives_the_same_model() {
    for far in [false, true] {
        let c = building(far);
        let dir = Scratch::new(&format!("prescan-laz-{far}"));
        let p = dir.join("b.laz");
        let f = std::fs::File::create(&p).unwrap();
        spacewise_cloud::las::write(std::io::BufWriter::new(f), &c, &ClassMap::thesis(), true)
            .unwrap();
        let opts = ReadOptions::new(Role::Points);
        let (mut read, mut pre) = (PointCloud::default(), Prescan::new(true));
        spacewise_cloud::read_path_fed(&p, &opts, &ClassMap::thesis(), &mut read, &mut pre)
            .unwrap();
        let _ = std::fs::remove_file(&p);
        assert!(read.len() > 4 * (1 << 16), "several chunks: {}", read.len());
        let (fed, plain, covered) = both(&read, pre);
        assert!(covered, "every point handed on");
        assert!(
            fed.0.walls.len() >= 8,
            "a building: {} walls",
            fed.0.walls.len()
        );
        assert_eq!(
            fed.1.iter().any(|w| w.contains("1 point")),
            far,
            "the far point's warning: {:?}",
            fed.1
        );
        assert!(
            fed == plain,
            "far point {far}: warnings {:?} and {:?}",
            fed.1,
            plain.1
        );
    }
}

#[test]
fn a_laz_file_thinned_as_it_is_read_is_prescanned_and_gives_the_same_model() {
    // Every third point kept (`max_points` known before the read, from the header's count):
    // the columns are made at the thinned count and every run handed on in place.
    let c = building(false);
    let dir = Scratch::new("prescan-laz-thinned");
    let p = dir.join("b.laz");
    let f = std::fs::File::create(&p).unwrap();
    spacewise_cloud::las::write(std::io::BufWriter::new(f), &c, &ClassMap::thesis(), true).unwrap();
    let opts = ReadOptions {
        max_points: Some(c.len() / 3),
        ..ReadOptions::new(Role::Points)
    };
    let (mut read, mut pre) = (PointCloud::default(), Prescan::new(true));
    spacewise_cloud::read_path_fed(&p, &opts, &ClassMap::thesis(), &mut read, &mut pre).unwrap();
    assert_eq!(read.len(), c.len().div_ceil(4), "every fourth point");
    let (fed, plain, covered) = both(&read, pre);
    assert!(covered, "every point handed on");
    assert!(fed == plain, "warnings {:?} and {:?}", fed.1, plain.1);
}

#[test]
fn a_text_file_thinned_while_read_is_not_prescanned_and_gives_the_same_model() {
    let c = building(false);
    let dir = Scratch::new("prescan-txt");
    let p = dir.join("b.txt");
    let f = std::io::BufWriter::new(std::fs::File::create(&p).unwrap());
    text::write(f, &c, &ClassMap::thesis(), text::WriteLayout::Combined).unwrap();
    for max in [None, Some(150_000)] {
        let opts = ReadOptions {
            max_points: max,
            ..ReadOptions::new(Role::Combined)
        };
        let (mut read, mut pre) = (PointCloud::default(), Prescan::new(true));
        spacewise_cloud::read_path_fed(&p, &opts, &ClassMap::thesis(), &mut read, &mut pre)
            .unwrap();
        let (fed, plain, covered) = both(&read, pre);
        // Thinned after 2^17 points were read and handed on: what was handed on is not the
        // cloud's any more.
        assert_eq!(covered, max.is_none(), "max_points {max:?}");
        assert!(
            fed == plain,
            "max_points {max:?}: warnings {:?} and {:?}",
            fed.1,
            plain.1
        );
    }
    let _ = std::fs::remove_file(&p);
}
