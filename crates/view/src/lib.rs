//! `waterline view`: a window to fly over the water in, switching methods
//! while it moves. The renderer draws each frame as it does headless;
//! `swapchain::Presenter` blits it to the window.
//!
//! Keys: mouse look while a button is held; W A S D, Q and E (down, up),
//! Shift faster; P plays or pauses the scene's camera path; Space pauses
//! the waves and the objects; Tab (Shift+Tab) and 1-9, 0 switch the method;
//! F switches the wave filter (none, mean, lean, lean-aniso); C shows two
//! methods side by side; F12 saves a screenshot; Escape closes.
//!
//! For scripts and tests: `frames` follows the scene's camera path for that
//! many frames, 1/60 s of scene time apart, and exits; `screenshot_at`
//! saves one of them as shown; `script` feeds key presses and resizes at
//! given frames, through the same handlers as the window's own events.

use std::path::{Path, PathBuf};
use std::time::Instant;

use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

use crate::fly::{FlyCamera, Held};
use crate::swapchain::{PresentMode, Presented, Presenter};
use waterline::error::{Error, Result};
use waterline::frame::Frame;
use waterline::gpu::{Gpu, GpuOptions};
use waterline::method::{Method, WaveFilter};
use waterline::output::{self, Staged};
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::Scene;

pub mod fly;
mod script;
pub mod swapchain;
pub use script::{parse_script, ScriptAction, ScriptEvent};

/// Scene seconds between frames when a run follows the path (`frames`).
pub const SCRIPTED_FRAME_SECONDS: f64 = 1.0 / 60.0;

#[derive(Clone, Debug)]
pub struct ViewOptions {
    pub method: Method,
    /// The two methods `C` shows side by side (left, right).
    pub compare: [Method; 2],
    /// Start with the comparison shown.
    pub comparing: bool,
    pub present_mode: PresentMode,
    pub gpu: GpuOptions,
    /// Follow the camera path for this many frames, then exit.
    pub frames: Option<usize>,
    /// Save frame K (0-based) as shown to this file.
    pub screenshot_at: Option<(usize, PathBuf)>,
    /// Events at frames (`ScriptEvent`).
    pub script: Vec<ScriptEvent>,
}

/// What a view run ended with, for its last line.
#[derive(Clone, Debug)]
pub struct ViewReport {
    pub frames: usize,
    pub device: String,
    /// The median GPU time of a frame's rendering (timestamps: the
    /// renderer's passes, both methods' when side by side), and the median
    /// wall time from one frame to the next (rendering, encoding, present).
    pub gpu_ms: f64,
    pub frame_ms: f64,
    pub camera: waterline::scene::Camera,
    pub method: Method,
}

/// Opens the window and runs until it is closed (or the scripted frames are done).
pub fn run(scene: Scene, options: ViewOptions, log: &mut dyn FnMut(&str)) -> Result<ViewReport> {
    let event_loop = EventLoop::new().map_err(|e| Error::NoDisplay(e.to_string()))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App::new(scene, options, log);
    event_loop.run_app(&mut app).map_err(|e| Error::NoDisplay(e.to_string()))?;
    app.finish()
}

/// The GPU side of the window; declared so that the renderer and the
/// presenter drop before the window they draw into.
struct Live {
    renderer: Renderer,
    presenter: Presenter,
    gpu: Gpu,
    window: Window,
}

struct App<'a> {
    scene: Scene,
    options: ViewOptions,
    log: &'a mut dyn FnMut(&str),
    live: Option<Live>,
    error: Option<Error>,
    staged: Staged,
    /// Where the camera is when not on the path.
    fly: FlyCamera,
    held: Held,
    looking: bool,
    last_cursor: Option<(f64, f64)>,
    method: Method,
    /// The wave filter of every frame shown (F switches it).
    waves: WaveFilter,
    comparing: bool,
    /// Seconds along the camera path, and whether it plays.
    path_time: f64,
    playing: bool,
    /// Seconds of the waves and the objects, and whether they move.
    scene_time: f64,
    moving: bool,
    frame: usize,
    last_frame: Option<Instant>,
    gpu_ms: f64,
    fps: f64,
    gpu_samples: Vec<f64>,
    frame_samples: Vec<f64>,
    last_title: Option<Instant>,
    minimised: bool,
    size: [u32; 2],
}

impl<'a> App<'a> {
    fn new(scene: Scene, options: ViewOptions, log: &'a mut dyn FnMut(&str)) -> App<'a> {
        let start = scene.time_span().map_or(0.0, |s| s.0);
        let fly = FlyCamera::from_camera(&scene.camera_at(start));
        let scripted = options.frames.is_some();
        App {
            staged: Staged::protecting(&scene.inputs()),
            size: scene.size,
            method: options.method,
            comparing: options.comparing,
            playing: scripted && scene.camera_path.is_some(),
            scene,
            options,
            log,
            live: None,
            error: None,
            fly,
            held: Held::default(),
            looking: false,
            last_cursor: None,
            path_time: start,
            scene_time: start,
            moving: true,
            waves: WaveFilter::default(),
            frame: 0,
            last_frame: None,
            gpu_ms: 0.0,
            fps: 0.0,
            gpu_samples: Vec::new(),
            frame_samples: Vec::new(),
            last_title: None,
            minimised: false,
        }
    }

    fn finish(mut self) -> Result<ViewReport> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        let live = self.live.take().ok_or_else(|| Error::NoDisplay("the window never opened".into()))?;
        let device = live.gpu.info.name.clone();
        let gpu = live.gpu.clone();
        drop(live);
        gpu.check_validation()?;
        std::mem::take(&mut self.staged).commit()?;
        // The middle value (the mean of the two middle ones), as the
        // lab's statistics take it; NaN for none.
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            match v.len() {
                0 => f64::NAN,
                n if n % 2 == 1 => v[n / 2],
                n => (v[n / 2 - 1] + v[n / 2]) / 2.0,
            }
        };
        Ok(ViewReport {
            frames: self.frame,
            device,
            gpu_ms: median(&mut self.gpu_samples),
            frame_ms: median(&mut self.frame_samples),
            camera: self.camera(),
            method: self.method,
        })
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: Error) {
        if self.error.is_none() {
            self.error = Some(e);
        }
        event_loop.exit();
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<Live> {
        let title = format!("waterline: {}", self.scene.name);
        let attributes = Window::default_attributes()
            .with_title(title)
            .with_inner_size(PhysicalSize::new(self.size[0], self.size[1]));
        let window = event_loop.create_window(attributes).map_err(|e| Error::NoDisplay(e.to_string()))?;
        let display = event_loop.display_handle().map_err(|e| Error::NoDisplay(e.to_string()))?.as_raw();
        let handle = window.window_handle().map_err(|e| Error::NoDisplay(e.to_string()))?.as_raw();
        let required =
            ash_window::enumerate_required_extensions(display).map_err(|e| Error::vulkan("surface extensions", e))?;
        let mut gpu_options = self.options.gpu.clone();
        // SAFETY: ash-window's names are static, NUL-terminated strings.
        gpu_options.surface_extensions = required.iter().map(|&p| unsafe { std::ffi::CStr::from_ptr(p) }).collect();
        let gpu = Gpu::new(&gpu_options)?;
        gpu.arm_faults_from_env();
        let inner = window.inner_size();
        self.size = [inner.width.max(1), inner.height.max(1)];
        // SAFETY: the window lives in `Live` beside the presenter, and drops after it.
        let presenter = unsafe { Presenter::new(&gpu, display, handle, self.size, self.options.present_mode)? };
        let renderer = self.renderer(&gpu)?;
        (self.log)(&format!(
            "window {}x{} on {} ({:?}); keys: mouse+button look, WASD QE Shift fly, P path, Space pause, Tab/1-9 method, F waves, C compare, F12 screenshot",
            self.size[0], self.size[1], gpu.info.name, presenter.present_mode
        ));
        Ok(Live { renderer, presenter, gpu, window })
    }

    fn renderer(&mut self, gpu: &Gpu) -> Result<Renderer> {
        self.scene.set_size(self.size)?;
        let mut methods = vec![self.method];
        if self.comparing {
            methods.extend(self.options.compare);
        }
        Renderer::new(gpu, &self.scene, RendererOptions { methods, ..Default::default() })
    }

    fn camera(&self) -> waterline::scene::Camera {
        if self.playing {
            self.scene.camera_at(self.path_time)
        } else {
            self.fly.camera()
        }
    }

    fn key(&mut self, event_loop: &ActiveEventLoop, code: KeyCode, pressed: bool) {
        let held = &mut self.held;
        match code {
            KeyCode::KeyW => held.forward = pressed,
            KeyCode::KeyS => held.back = pressed,
            KeyCode::KeyA => held.left = pressed,
            KeyCode::KeyD => held.right = pressed,
            KeyCode::KeyQ => held.down = pressed,
            KeyCode::KeyE => held.up = pressed,
            KeyCode::ShiftLeft | KeyCode::ShiftRight => held.fast = pressed,
            _ => {}
        }
        if !pressed {
            return;
        }
        let every: Vec<Method> = Method::every().collect();
        let digit = [
            KeyCode::Digit1,
            KeyCode::Digit2,
            KeyCode::Digit3,
            KeyCode::Digit4,
            KeyCode::Digit5,
            KeyCode::Digit6,
            KeyCode::Digit7,
            KeyCode::Digit8,
            KeyCode::Digit9,
            KeyCode::Digit0,
        ]
        .iter()
        .position(|&k| k == code);
        match code {
            KeyCode::Escape => event_loop.exit(),
            KeyCode::Tab => {
                let i = every.iter().position(|&m| m == self.method).unwrap_or(0);
                let n = every.len();
                let next = if self.held.fast { (i + n - 1) % n } else { (i + 1) % n };
                self.set_method(every[next]);
            }
            KeyCode::KeyP => {
                if self.scene.camera_path.is_some() {
                    if self.playing {
                        // Paused: flown on from where the path had it.
                        self.fly = FlyCamera::from_camera(&self.scene.camera_at(self.path_time));
                    }
                    self.playing = !self.playing;
                    (self.log)(if self.playing { "camera path playing" } else { "camera path paused" });
                }
            }
            KeyCode::KeyF => {
                let every: Vec<WaveFilter> = WaveFilter::every().collect();
                let i = every.iter().position(|&w| w == self.waves).unwrap_or(0);
                self.waves = every[(i + 1) % every.len()];
                (self.log)(&format!("waves {}", self.waves));
            }
            KeyCode::Space => {
                self.moving = !self.moving;
                (self.log)(if self.moving { "waves and objects moving" } else { "waves and objects paused" });
            }
            KeyCode::KeyC => {
                self.comparing = !self.comparing;
                let [a, b] = self.options.compare;
                (self.log)(&if self.comparing {
                    format!("comparing {a} | {b}")
                } else {
                    format!("method {}", self.method)
                });
            }
            KeyCode::F12 => {
                let name = format!("waterline-{}-{:.2}s.png", self.shown(), self.scene_time);
                match self.capture_now() {
                    Ok(image) => match output::write_png(Path::new(&name), &image) {
                        Ok(()) => (self.log)(&format!("screenshot {name}")),
                        Err(e) => (self.log)(&format!("screenshot failed: {e}")),
                    },
                    Err(e) => self.fail(event_loop, e),
                }
            }
            _ => {
                if let Some(i) = digit.filter(|&i| i < every.len()) {
                    self.set_method(every[i]);
                }
            }
        }
    }

    /// What is on screen: the method, or the two side by side.
    fn shown(&self) -> String {
        if self.comparing {
            format!("{}-vs-{}", self.options.compare[0], self.options.compare[1])
        } else {
            self.method.to_string()
        }
    }

    fn set_method(&mut self, method: Method) {
        if method != self.method {
            (self.log)(&format!("method {} -> {method}", self.method));
            self.method = method;
        }
    }

    fn apply_script(&mut self, event_loop: &ActiveEventLoop) {
        let due: Vec<ScriptAction> =
            self.options.script.iter().filter(|e| e.frame == self.frame).map(|e| e.action.clone()).collect();
        for action in due {
            match action {
                ScriptAction::Key { code, pressed } => self.key(event_loop, code, pressed),
                ScriptAction::Look(dx, dy) => self.fly.look(dx, dy),
                ScriptAction::Resize([w, h]) => {
                    if let Some(live) = &self.live {
                        let _ = live.window.request_inner_size(PhysicalSize::new(w, h));
                    }
                }
            }
        }
    }

    fn resized(&mut self, size: PhysicalSize<u32>) -> Result<()> {
        self.minimised = size.width == 0 || size.height == 0;
        if self.minimised || [size.width, size.height] == self.size {
            return Ok(());
        }
        self.size = [size.width, size.height];
        let Some(mut live) = self.live.take() else { return Ok(()) };
        live.presenter.rebuild(self.size)?;
        // The targets that depend on the size: a renderer for it (the
        // pipelines come from the cache).
        let gpu = live.gpu.clone();
        drop(std::mem::replace(&mut live.renderer, self.renderer(&gpu)?));
        (self.log)(&format!("resized to {}x{}", self.size[0], self.size[1]));
        self.live = Some(live);
        Ok(())
    }

    /// Draws one frame and presents it; with `capture`, returns it as shown.
    fn draw(&mut self, capture: bool) -> Result<Option<image::RgbImage>> {
        let camera = self.camera();
        let size = self.size;
        let comparing = self.comparing;
        let methods = if comparing { self.options.compare.to_vec() } else { vec![self.method] };
        let time = self.scene_time as f32;
        let scene = &self.scene;
        let Some(live) = self.live.as_mut() else { return Ok(None) };
        let mut gpu_ms = 0.0;
        let half = size[0] / 2;
        let mut frame = Frame::at(scene, methods[0], time).with_waves(self.waves);
        frame.camera = camera;
        for (i, &method) in methods.iter().enumerate() {
            frame.lookup.shading = waterline::method::Shading::Lookup(method);
            let stats = live.renderer.render(&live.gpu, &frame)?;
            gpu_ms += stats.gpu_ms;
            // Side by side, each half of the picture is that half of its own method's frame.
            let rect = match (methods.len(), i) {
                (1, _) => [0, 0, size[0], size[1]],
                (_, 0) => [0, 0, half, size[1]],
                _ => [half, 0, size[0] - half, size[1]],
            };
            live.presenter.encode(&live.renderer.colour_source(rect), &scene.picture)?;
        }
        let shown = match live.presenter.present(size, capture)? {
            Presented::Shown(image) => image,
            Presented::Rebuilt => None,
        };
        self.gpu_samples.push(gpu_ms);
        let alpha = 0.1;
        self.gpu_ms = if self.gpu_ms == 0.0 { gpu_ms } else { self.gpu_ms + alpha * (gpu_ms - self.gpu_ms) };
        Ok(shown)
    }

    fn capture_now(&mut self) -> Result<image::RgbImage> {
        self.draw(true)?.ok_or_else(|| Error::Unsupported("the window could not be captured".into()))
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        if self.minimised {
            return Ok(());
        }
        self.apply_script(event_loop);
        let now = Instant::now();
        let seconds = match self.options.frames {
            Some(_) => SCRIPTED_FRAME_SECONDS,
            None => self.last_frame.map_or(0.0, |t| (now - t).as_secs_f64()).min(0.25),
        };
        if let Some(t) = self.last_frame {
            let dt = (now - t).as_secs_f64().max(1e-6);
            self.frame_samples.push(dt * 1000.0);
            self.fps = if self.fps == 0.0 { 1.0 / dt } else { self.fps + 0.1 * (1.0 / dt - self.fps) };
        }
        self.last_frame = Some(now);
        if !self.playing {
            self.fly.fly(self.held, seconds, self.scene.water.height + self.scene.water.crest());
        }
        let capture = self.options.screenshot_at.as_ref().is_some_and(|(k, _)| *k == self.frame);
        let shown = self.draw(capture)?;
        if let (true, Some(image), Some((_, path))) = (capture, shown, self.options.screenshot_at.clone()) {
            self.staged.png(&path, &image)?;
            (self.log)(&format!("frame {} saved to {}", self.frame, path.display()));
        }
        self.frame += 1;
        if self.playing {
            self.path_time += seconds;
        }
        if self.moving {
            self.scene_time += seconds;
        }
        if self.last_title.is_none_or(|t| (now - t).as_secs_f64() > 0.25) {
            self.last_title = Some(now);
            if let Some(live) = &self.live {
                live.window.set_title(&format!(
                    "waterline: {}, {}: {:.2} ms GPU, {:.0} fps",
                    self.scene.name,
                    self.shown().replace("-vs-", " | "),
                    self.gpu_ms,
                    self.fps
                ));
            }
        }
        if self.options.frames.is_some_and(|n| self.frame >= n) {
            event_loop.exit();
        }
        Ok(())
    }
}

impl ApplicationHandler for App<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.live.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(live) => {
                live.window.request_redraw();
                self.live = Some(live);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let result = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                Ok(())
            }
            WindowEvent::Resized(size) => self.resized(size),
            WindowEvent::KeyboardInput { event, .. } => {
                if let PhysicalKey::Code(code) = event.physical_key {
                    if !event.repeat {
                        self.key(event_loop, code, event.state == ElementState::Pressed);
                    }
                }
                Ok(())
            }
            WindowEvent::MouseInput { state, button: MouseButton::Left | MouseButton::Right, .. } => {
                self.looking = state == ElementState::Pressed;
                self.last_cursor = None;
                Ok(())
            }
            WindowEvent::CursorMoved { position, .. } => {
                if self.looking && !self.playing {
                    if let Some((x, y)) = self.last_cursor {
                        self.fly.look(position.x - x, position.y - y);
                    }
                    self.last_cursor = Some((position.x, position.y));
                }
                Ok(())
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            _ => Ok(()),
        };
        if let Err(e) = result {
            self.fail(event_loop, e);
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        // Minimised, the window is not drawn and the loop waits for events
        // instead of spinning.
        event_loop.set_control_flow(if self.minimised { ControlFlow::Wait } else { ControlFlow::Poll });
        if let Some(live) = &self.live {
            if !self.minimised {
                live.window.request_redraw();
            }
        }
    }
}
