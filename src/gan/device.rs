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
