//! Devices: flex (pure-Rust CPU) or wgpu (Vulkan/Metal/DX natively, WebGPU in the browser).
//! The engine takes any of them; this only opens them and names the adapter.

use burn::prelude::*;

/// A wgpu device and its adapter's name (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)" on lavapipe).
/// Opened once per process: later calls return the same device.
#[cfg(not(target_arch = "wasm32"))]
pub fn wgpu() -> Result<(Device, String), String> {
    use std::sync::OnceLock;
    static WGPU: OnceLock<Result<(Device, String), String>> = OnceLock::new();
    WGPU.get_or_init(|| {
        let (device, setup) = Device::wgpu_options().init_with_setup().map_err(|e| format!("no wgpu device: {e}"))?;
        Ok((device, setup.adapter.get_info().name))
    })
    .clone()
}

/// The browser's WebGPU device (call once, before creating any tensor on it).
pub async fn wgpu_async() -> Result<(Device, String), String> {
    let (device, setup) = Device::wgpu_options().init_with_setup_async().await.map_err(|e| format!("no WebGPU device: {e}"))?;
    Ok((device, setup.adapter.get_info().name))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Config, Prepared, Preset, Trainer};
    use motif_demo::fixtures::walk;
    use motif_motion::features::FeatureOptions;

    #[test]
    fn wgpu_on_lavapipe_agrees_with_flex_and_generates() {
        let (gpu, adapter) = match wgpu() {
            Ok(found) => found,
            Err(e) => {
                // scripts/setup-test.sh installs lavapipe, so under CI this fails.
                motif_testdata::absent(&format!("a wgpu device ({e}; install mesa-vulkan-drivers and libvulkan1)"));
                return;
            }
        };
        assert!(adapter.contains("llvmpipe"), "expected Mesa's lavapipe, got adapter {adapter:?}");
        let prepared = Prepared::new(&walk(40), FeatureOptions::default()).unwrap();
        let config = Config {
            hidden: vec![16, 16, 16],
            iterations: 4,
            check_every: 2,
            coarsest_ratio: 0.3,
            growth: 1.6,
            ..Config::preset(Preset::Fast)
        };
        let first_level = |device: &Device| {
            let mut t = Trainer::new(prepared.train_data(), config.clone(), device).unwrap();
            pollster::block_on(t.step(config.iterations)).unwrap();
            t.finish().unwrap()
        };
        let (cpu, gpu_gan) = (first_level(&Device::flex()), first_level(&gpu));
        // Same host-drawn weights and noise: only float summation order differs.
        for ((wc, bc), (wg, bg)) in cpu.generators[0].0.iter().zip(&gpu_gan.generators[0].0) {
            for (a, b) in wc.iter().chain(bc).zip(wg.iter().chain(bg)) {
                assert!((a - b).abs() < 1e-3, "flex {a} vs wgpu {b}");
            }
        }
        let out = pollster::block_on(gpu_gan.generate_features(&gpu, 70, 5, 0)).unwrap();
        assert_eq!(out.len(), 70 * gpu_gan.channels);
        assert!(out.iter().all(|v| v.is_finite()));
        let on_cpu = pollster::block_on(gpu_gan.generate_features(&Device::flex(), 70, 5, 0)).unwrap();
        assert!(out.iter().zip(&on_cpu).all(|(a, b)| (a - b).abs() < 1e-2 * (1.0 + b.abs())));
    }
}
