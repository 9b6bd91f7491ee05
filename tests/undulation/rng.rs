//! The portable seeded generator: reference outputs, stored values, means.

use gearnoise::excitation::undulation::rng::{
    draw_heights, draw_phases, ln, PhaseDistribution, SplitMix64, Xoshiro256StarStar,
};

use super::model;

const ALL: [PhaseDistribution; 5] = [
    PhaseDistribution::Uniform,
    PhaseDistribution::Exponential,
    PhaseDistribution::ChiSquare,
    PhaseDistribution::Poisson,
    PhaseDistribution::Rayleigh,
];

#[test]
fn generators_match_their_published_reference_outputs() {
    // SplitMix64 with seed 1234567 (Vigna's reference splitmix64.c).
    let mut sm = SplitMix64::new(1_234_567);
    let out: Vec<u64> = (0..5).map(|_| sm.next_u64()).collect();
    assert_eq!(
        out,
        [
            6_457_827_717_110_365_317,
            3_203_168_211_198_807_973,
            9_817_491_932_198_370_423,
            4_593_380_528_125_082_431,
            16_408_922_859_458_223_821,
        ]
    );
    // xoshiro256** from the state {1, 2, 3, 4}.
    let mut x = Xoshiro256StarStar::from_state([1, 2, 3, 4]);
    let out: Vec<u64> = (0..5).map(|_| x.next_u64()).collect();
    assert_eq!(
        out,
        [
            11_520,
            0,
            1_509_978_240,
            1_215_971_899_390_074_240,
            1_216_172_134_540_287_360,
        ]
    );
}

/// Values computed once with this generator; they must never change (the
/// reproducibility contract of docs/model.md §4).
#[test]
fn stored_values_for_seed_1() {
    let mut x = Xoshiro256StarStar::seed_from_u64(1);
    let out: Vec<u64> = (0..4).map(|_| x.next_u64()).collect();
    assert_eq!(
        out,
        [
            12_966_619_160_104_079_557,
            9_600_361_134_598_540_522,
            10_590_380_919_521_690_900,
            7_218_738_570_589_545_383,
        ]
    );
    let stored: [(PhaseDistribution, [f64; 4]); 5] = [
        (
            PhaseDistribution::Uniform,
            [
                4.41658813419943,
                3.2699997237180325,
                3.6072124991319714,
                2.4587901226288214,
            ],
        ),
        (
            PhaseDistribution::Exponential,
            [
                3.813139457720676,
                2.3086911397035865,
                2.6815506607272988,
                1.5597276580747141,
            ],
        ),
        (
            PhaseDistribution::ChiSquare,
            [
                2.4275199735799795,
                1.4697584278251492,
                1.7071281712243505,
                0.9929534666389453,
            ],
        ),
        (PhaseDistribution::Poisson, [3.0, 4.0, 1.0, 0.0]),
        (
            PhaseDistribution::Rayleigh,
            [
                2.447379303202575,
                1.904332839067351,
                2.052357163844751,
                1.5652522084648746,
            ],
        ),
    ];
    for (dist, values) in stored {
        assert_eq!(draw_phases(dist, 1, 4), values, "{dist:?}");
    }
    assert_eq!(
        draw_heights(1.0, 1, 4),
        [
            1.405843666317701,
            1.0408732398777139,
            1.148211400039445,
            0.7826572040838089
        ]
    );
}

#[test]
fn parameters_use_the_generator_tooth_by_tooth() {
    for (word, dist) in [
        "uniform",
        "exponential",
        "chi_square",
        "poisson",
        "rayleigh",
    ]
    .into_iter()
    .zip(ALL)
    {
        let m = model(&[
            "undulation.pinion.kind=random_phase",
            &format!("undulation.pinion.phase_distribution={word}"),
            "undulation.pinion.seed=1",
        ]);
        let phases = m.pinion_surface.phases().expect("sine kind");
        assert_eq!(phases, draw_phases(dist, 1, 28).as_slice(), "{word}");
        assert_eq!(&phases[..4], &draw_phases(dist, 1, 4)[..], "{word}");
        assert!(m
            .pinion_surface
            .heights()
            .expect("sine")
            .iter()
            .all(|&h| h == 1e-6));
    }
    let m = model(&[
        "undulation.pinion.kind=random_height",
        "undulation.pinion.amplitude_um=2",
        "undulation.pinion.seed=1",
    ]);
    let heights = m.pinion_surface.heights().expect("sine kind");
    assert_eq!(heights, draw_heights(2e-6, 1, 28).as_slice());
    assert!(m
        .pinion_surface
        .phases()
        .expect("sine")
        .iter()
        .all(|&p| p == 0.5));
}

#[test]
fn different_seeds_differ() {
    for dist in ALL {
        let a = draw_phases(dist, 1, 28);
        for seed in [0, 2, 3, 1 << 40, 9_007_199_254_740_991] {
            assert_ne!(a, draw_phases(dist, seed, 28), "{dist:?} seed {seed}");
        }
        assert_eq!(a, draw_phases(dist, 1, 28), "{dist:?} is not reproducible");
    }
    assert_ne!(draw_heights(1.0, 1, 28), draw_heights(1.0, 2, 28));
    let phases = |seed: &str| {
        model(&["undulation.pinion.kind=random_phase", seed])
            .pinion_surface
            .phases()
            .expect("sine")
            .to_vec()
    };
    assert_ne!(
        phases("undulation.pinion.seed=1"),
        phases("undulation.pinion.seed=2")
    );
}

#[test]
fn sample_means_match_the_stated_means() {
    use std::f64::consts::PI;
    let stated = [PI, PI, 2.0, 3.0, 0.5 * PI * (0.5 * PI).sqrt()];
    for (dist, mean) in ALL.into_iter().zip(stated) {
        assert!((dist.mean() - mean).abs() < 1e-12, "{dist:?}");
        let draws = draw_phases(dist, 12_345, 100_000);
        let sample_mean = draws.iter().sum::<f64>() / draws.len() as f64;
        assert!(
            (sample_mean / mean - 1.0).abs() < 0.02,
            "{dist:?}: sample mean {sample_mean}, stated {mean}"
        );
        assert!(draws.iter().all(|&p| p >= 0.0 && p.is_finite()), "{dist:?}");
        match dist {
            PhaseDistribution::Uniform => assert!(draws.iter().all(|&p| p < 2.0 * PI)),
            PhaseDistribution::Poisson => assert!(draws.iter().all(|&p| p.fract() == 0.0)),
            _ => {}
        }
    }
    // Variance of the Poisson draws is its mean, 3.
    let draws = draw_phases(PhaseDistribution::Poisson, 99, 100_000);
    let mean = draws.iter().sum::<f64>() / draws.len() as f64;
    let var = draws.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / draws.len() as f64;
    assert!((var / 3.0 - 1.0).abs() < 0.03, "Poisson variance {var}");
    // Heights: uniform on [0, 2H), mean H.
    let heights = draw_heights(1.5, 4, 100_000);
    let mean = heights.iter().sum::<f64>() / heights.len() as f64;
    assert!((mean / 1.5 - 1.0).abs() < 0.02, "height mean {mean}");
    assert!(heights.iter().all(|&h| (0.0..3.0).contains(&h)));
}

#[test]
fn portable_logarithm_agrees_with_the_platform_one() {
    let mut rng = Xoshiro256StarStar::seed_from_u64(5);
    for i in 0..200_000 {
        let x = if i % 2 == 0 {
            rng.next_f64_open0()
        } else {
            (rng.next_f64() * 1400.0 - 700.0).exp()
        };
        let (a, b) = (ln(x), x.ln());
        assert!(
            (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(f64::MIN_POSITIVE),
            "ln({x:e}) = {a} vs {b}"
        );
    }
    assert_eq!(ln(1.0), 0.0);
    assert!((ln(2.0) - std::f64::consts::LN_2).abs() <= f64::EPSILON);
    assert!(ln(0.0).is_nan() && ln(-1.0).is_nan() && ln(f64::INFINITY).is_nan());
}
