//! The page's preset menu (`motif_protocol::presets`, which cannot name the GAN crate) offers
//! exactly the presets the engine reads, in the GAN's order.

#[test]
fn the_menu_offers_every_preset_the_engine_reads() {
    let engine: Vec<&str> = motif_gan::Preset::ALL.iter().map(|preset| preset.name()).collect();
    assert_eq!(motif_protocol::presets::NAMES.to_vec(), engine);
}
