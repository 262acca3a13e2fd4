//! The GPU context: entry, instance, optional validation, physical device,
//! logical device with one graphics queue, allocator and a command pool.
//! `Gpu` is a shared handle to it; every GPU object keeps one, so the device
//! outlives everything made from it.

use std::ffi::{c_void, CStr, CString};
use std::marker::PhantomData;
use std::mem::ManuallyDrop;
use std::ops::Deref;
use std::rc::Rc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use ash::{ext, vk};
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, Allocator, AllocatorCreateDesc};
use gpu_allocator::AllocatorDebugSettings;

use super::labels::LabelLog;
use super::validation::{self, debug_callback, ValidationLog};
use crate::error::{Error, Result, VkResultExt};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// How to create the context.
#[derive(Clone, Debug, Default)]
pub struct GpuOptions {
    /// Enable the Khronos validation layer with synchronization validation;
    /// its errors are collected and can be read with `Gpu::validation_errors`.
    pub validate: bool,
    /// Pick the physical device whose name contains this text (case-insensitive).
    pub device_name: Option<String>,
    /// The instance extensions a window surface needs
    /// (`ash_window::enumerate_required_extensions`); when given, the device
    /// is made with `VK_KHR_swapchain` too. Empty for headless work.
    pub surface_extensions: Vec<&'static CStr>,
}

impl GpuOptions {
    /// Validation is on when asked for, or when `WATERLINE_VALIDATE` is set to
    /// anything but `0`.
    pub fn from_env(validate: bool, device_name: Option<String>) -> Self {
        let env = std::env::var("WATERLINE_VALIDATE").map(|v| v != "0").unwrap_or(false);
        GpuOptions { validate: validate || env, device_name, surface_extensions: Vec::new() }
    }
}

/// Facts about the chosen device, for `waterline info` and reports.
#[derive(Clone, Debug)]
pub struct DeviceInfo {
    pub name: String,
    pub kind: String,
    pub driver: String,
    pub api_version: String,
    pub timestamp_period_ns: f32,
    pub timestamp_valid_bits: u32,
    pub max_image_dimension_2d: u32,
    pub max_push_constants_size: u32,
    pub max_color_attachments: u32,
    /// The size of the largest device-local memory heap, bytes.
    pub device_local_bytes: u64,
    /// Whether the device is the CPU (lavapipe): its memory is the host's.
    pub is_cpu: bool,
    pub validation: bool,
    /// The anisotropy samplers may ask for: the device's limit, at most 16;
    /// 1 where it lacks samplerAnisotropy (the feature is enabled where it
    /// has it).
    pub max_anisotropy: f32,
}

/// A shared handle to the context: cloning it is cheap, and the context is
/// destroyed when the last handle (the last GPU object made from it) drops.
/// It stays on the thread that made it (neither `Send` nor `Sync`): the
/// queue and the command pool that every handle reaches must not be used
/// from two threads at once, and nothing here locks them.
#[derive(Clone)]
pub struct Gpu(Arc<Context>, PhantomData<Rc<()>>);

impl Deref for Gpu {
    type Target = Context;

    fn deref(&self) -> &Context {
        &self.0
    }
}

/// The context behind `Gpu`.
pub struct Context {
    pub entry: ash::Entry,
    pub instance: ash::Instance,
    pub physical_device: vk::PhysicalDevice,
    pub device: ash::Device,
    pub queue: vk::Queue,
    pub queue_family: u32,
    allocator: ManuallyDrop<Mutex<Allocator>>,
    pub(crate) command_pool: vk::CommandPool,
    /// Every pipeline is made through it, so that a pipeline made again in
    /// the same process (another renderer, a method used again) is cheap.
    pub(crate) pipeline_cache: vk::PipelineCache,
    pub info: DeviceInfo,
    debug_utils_instance: Option<ext::debug_utils::Instance>,
    debug_utils_device: Option<ext::debug_utils::Device>,
    messenger: vk::DebugUtilsMessengerEXT,
    pub(super) log: Arc<ValidationLog>,
    /// The debug labels open and recorded (`labels.rs`).
    pub(super) labels: Mutex<LabelLog>,
    /// Vulkan objects made through the gpu layer (allocations aside), and
    /// names given to objects, so far (`naming_counts`).
    pub(super) objects_created: AtomicUsize,
    pub(super) objects_named: AtomicUsize,
    /// Vulkan objects and allocations made through the gpu layer and not
    /// yet dropped.
    pub(super) live: AtomicUsize,
    /// Creations through the gpu layer so far.
    pub(super) creations: AtomicUsize,
    /// Fault injection: 0 when off, else one more than the creations that
    /// still succeed before one fails.
    pub(super) fail_countdown: AtomicUsize,
    /// Fault injection: 0 when off, else one more than the submissions that
    /// still succeed before the device is taken as lost.
    pub(super) lose_countdown: AtomicUsize,
    /// Whether an injected creation failure is an out-of-device-memory
    /// error rather than `Error::Injected`.
    pub(super) fail_as_out_of_memory: AtomicBool,
}

fn device_kind_rank(kind: vk::PhysicalDeviceType) -> u32 {
    match kind {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

fn device_kind_name(kind: vk::PhysicalDeviceType) -> &'static str {
    match kind {
        vk::PhysicalDeviceType::DISCRETE_GPU => "discrete GPU",
        vk::PhysicalDeviceType::INTEGRATED_GPU => "integrated GPU",
        vk::PhysicalDeviceType::VIRTUAL_GPU => "virtual GPU",
        vk::PhysicalDeviceType::CPU => "CPU",
        _ => "other",
    }
}

fn version_string(v: u32) -> String {
    format!("{}.{}.{}", vk::api_version_major(v), vk::api_version_minor(v), vk::api_version_patch(v))
}

impl Gpu {
    pub fn new(options: &GpuOptions) -> Result<Gpu> {
        // SAFETY: loading the system's Vulkan loader library.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| Error::NoLoader(e.to_string()))?;

        // Instance: the validation layer when asked for; debug utils whenever
        // the instance offers it (the loader does, and so do RenderDoc and
        // Nsight, which inject it), so that a capture shows names and labels.
        // SAFETY: plain enumeration calls on a loaded entry.
        let layers = unsafe { entry.enumerate_instance_layer_properties() }.vk("vkEnumerateInstanceLayerProperties")?;
        let has_layer = layers.iter().any(|l| l.layer_name_as_c_str().map(|n| n == VALIDATION_LAYER).unwrap_or(false));
        if options.validate && !has_layer {
            return Err(Error::NoValidationLayer);
        }
        // SAFETY: as above.
        let extensions = unsafe { entry.enumerate_instance_extension_properties(None) }
            .vk("vkEnumerateInstanceExtensionProperties")?;
        let has_debug_utils = options.validate
            || extensions
                .iter()
                .any(|e| e.extension_name_as_c_str().map(|n| n == ext::debug_utils::NAME).unwrap_or(false));

        let app_name = c"waterline";
        let app_info = vk::ApplicationInfo::default()
            .application_name(app_name)
            .engine_name(app_name)
            .api_version(vk::API_VERSION_1_2);
        let mut layer_names = Vec::new();
        let mut extension_names = Vec::new();
        if options.validate {
            layer_names.push(VALIDATION_LAYER.as_ptr());
            extension_names.push(ext::validation_features::NAME.as_ptr());
        }
        if has_debug_utils {
            extension_names.push(ext::debug_utils::NAME.as_ptr());
        }
        for name in &options.surface_extensions {
            let present = extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(*name));
            if !present {
                return Err(Error::Unsupported(format!(
                    "the Vulkan loader lacks {}, which a window needs",
                    name.to_string_lossy()
                )));
            }
            extension_names.push(name.as_ptr());
        }
        // The validation layer of Debian 12 (1.3.239) takes its options through
        // VK_EXT_validation_features: turn synchronization validation on.
        let enabled_features = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut validation_features =
            vk::ValidationFeaturesEXT::default().enabled_validation_features(&enabled_features);
        let log = Arc::new(ValidationLog::default());
        // What the layer says goes to `log`; info and verbose messages, and
        // performance hints, are asked for only when they would be logged.
        let severity = validation::severities();
        let message_types = validation::message_types();
        let mut messenger_info = vk::DebugUtilsMessengerCreateInfoEXT::default()
            .message_severity(severity)
            .message_type(message_types)
            .pfn_user_callback(Some(debug_callback))
            .user_data(Arc::as_ptr(&log) as *mut c_void);
        let mut instance_info = vk::InstanceCreateInfo::default()
            .application_info(&app_info)
            .enabled_layer_names(&layer_names)
            .enabled_extension_names(&extension_names);
        if options.validate {
            // Chained so that instance creation itself is validated too.
            instance_info = instance_info.push_next(&mut validation_features).push_next(&mut messenger_info);
        }
        // SAFETY: the create info and everything it points to outlive the call.
        let instance = unsafe { entry.create_instance(&instance_info, None) }.map_err(|e| match e {
            // The loader says this when it finds no driver at all.
            vk::Result::ERROR_INCOMPATIBLE_DRIVER => Error::NoDevice(" (the Vulkan loader found no driver)".into()),
            e => Error::vulkan("vkCreateInstance", e),
        })?;
        log::debug!(
            "Vulkan instance made: validation {}, VK_EXT_debug_utils {}",
            if options.validate { "on" } else { "off" },
            if has_debug_utils { "on (objects named, passes labelled)" } else { "not offered" }
        );

        let debug_utils_instance = has_debug_utils.then(|| ext::debug_utils::Instance::new(&entry, &instance));
        let mut messenger = vk::DebugUtilsMessengerEXT::null();
        if options.validate {
            if let Some(utils) = &debug_utils_instance {
                let info = vk::DebugUtilsMessengerCreateInfoEXT::default()
                    .message_severity(severity)
                    .message_type(message_types)
                    .pfn_user_callback(Some(debug_callback))
                    .user_data(Arc::as_ptr(&log) as *mut c_void);
                // SAFETY: `log` is kept alive by the context until the messenger is destroyed.
                messenger = match unsafe { utils.create_debug_utils_messenger(&info, None) } {
                    Ok(m) => m,
                    Err(e) => {
                        // SAFETY: nothing was created from the instance.
                        unsafe { instance.destroy_instance(None) };
                        return Err(Error::vulkan("vkCreateDebugUtilsMessengerEXT", e));
                    }
                };
            }
        }

        let result = Context::with_instance(
            entry.clone(),
            instance.clone(),
            options,
            debug_utils_instance.clone(),
            messenger,
            log.clone(),
        );
        if result.is_err() {
            // SAFETY: nothing else was created from the instance that still lives.
            unsafe {
                if let Some(utils) = &debug_utils_instance {
                    if messenger != vk::DebugUtilsMessengerEXT::null() {
                        utils.destroy_debug_utils_messenger(messenger, None);
                    }
                }
                instance.destroy_instance(None);
            }
        }
        Ok(Gpu(Arc::new(result?), PhantomData))
    }

    /// The validation log, which stays readable after the context is gone.
    pub fn validation_log(&self) -> Arc<ValidationLog> {
        self.log.clone()
    }

    /// How many handles to the context exist (this one and every GPU object's).
    #[doc(hidden)]
    pub fn handle_count(&self) -> usize {
        Arc::strong_count(&self.0)
    }
}

impl Context {
    fn with_instance(
        entry: ash::Entry,
        instance: ash::Instance,
        options: &GpuOptions,
        debug_utils_instance: Option<ext::debug_utils::Instance>,
        messenger: vk::DebugUtilsMessengerEXT,
        log: Arc<ValidationLog>,
    ) -> Result<Context> {
        // SAFETY: enumeration on a live instance.
        let devices = unsafe { instance.enumerate_physical_devices() }.vk("vkEnumeratePhysicalDevices")?;
        let mut candidates = Vec::new();
        for &pd in &devices {
            // SAFETY: `pd` comes from this instance.
            let properties = unsafe { instance.get_physical_device_properties(pd) };
            let name = properties.device_name_as_c_str().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            // SAFETY: as above.
            let families = unsafe { instance.get_physical_device_queue_family_properties(pd) };
            let family = families.iter().position(|f| {
                f.queue_flags.contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE) && f.timestamp_valid_bits > 0
            });
            if let Some(family) = family {
                candidates.push((pd, properties, name, family as u32, families[family].timestamp_valid_bits));
            }
        }
        if candidates.is_empty() {
            return Err(Error::NoDevice(String::new()));
        }
        let names: Vec<String> = candidates.iter().map(|c| c.2.clone()).collect();
        let chosen = match &options.device_name {
            Some(wanted) => {
                let wanted_lower = wanted.to_lowercase();
                candidates.into_iter().find(|c| c.2.to_lowercase().contains(&wanted_lower)).ok_or_else(|| {
                    Error::NoDevice(format!(" named '{wanted}' (devices present: {})", names.join(", ")))
                })?
            }
            None => candidates
                .into_iter()
                .min_by_key(|c| device_kind_rank(c.1.device_type))
                .ok_or_else(|| Error::NoDevice(String::new()))?,
        };
        let (physical_device, properties, name, queue_family, timestamp_valid_bits) = chosen;

        // The passes need one optional feature: gl_ClipDistance for the water
        // clip plane. Anisotropic filtering, for the filtered waves'
        // reflection, is enabled where the device has it.
        // SAFETY: query on a physical device of this instance.
        let supported = unsafe { instance.get_physical_device_features(physical_device) };
        if supported.shader_clip_distance == vk::FALSE {
            return Err(Error::Unsupported(format!(
                "device '{name}' lacks shaderClipDistance, which the water clip plane needs"
            )));
        }
        if properties.limits.timestamp_compute_and_graphics == vk::FALSE {
            return Err(Error::Unsupported(format!("device '{name}' cannot write timestamps on its graphics queue")));
        }
        let anisotropic = supported.sampler_anisotropy == vk::TRUE;
        let features = vk::PhysicalDeviceFeatures::default().shader_clip_distance(true).sampler_anisotropy(anisotropic);
        let max_anisotropy = if anisotropic { properties.limits.max_sampler_anisotropy.clamp(1.0, 16.0) } else { 1.0 };
        let priorities = [1.0f32];
        let queue_infos =
            [vk::DeviceQueueCreateInfo::default().queue_family_index(queue_family).queue_priorities(&priorities)];
        let device_extensions = [ash::khr::swapchain::NAME.as_ptr()];
        let presents = !options.surface_extensions.is_empty();
        let mut device_info =
            vk::DeviceCreateInfo::default().queue_create_infos(&queue_infos).enabled_features(&features);
        if presents {
            device_info = device_info.enabled_extension_names(&device_extensions);
        }
        // SAFETY: valid create info; the device is destroyed in Drop.
        let device = unsafe { instance.create_device(physical_device, &device_info, None) }.vk("vkCreateDevice")?;
        // SAFETY: the queue was requested at device creation.
        let queue = unsafe { device.get_device_queue(queue_family, 0) };

        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.clone(),
            device: device.clone(),
            physical_device,
            // Leaks (allocations not freed when the allocator drops) are
            // logged at warn, which the binary prints by default; with
            // gpu_allocator at debug, the heaps too and each allocation's
            // backtrace in the leak report; at trace, every allocation and free.
            debug_settings: allocator_debug_settings(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        });
        let allocator = match allocator {
            Ok(a) => a,
            Err(source) => {
                // SAFETY: nothing was created from the device yet.
                unsafe { device.destroy_device(None) };
                return Err(Error::Allocation { name: "allocator".into(), source });
            }
        };

        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(queue_family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: valid create info.
        let command_pool = match unsafe { device.create_command_pool(&pool_info, None) } {
            Ok(pool) => pool,
            Err(e) => {
                drop(allocator);
                // SAFETY: the allocator, the only object made from the device, is gone.
                unsafe { device.destroy_device(None) };
                return Err(Error::vulkan("vkCreateCommandPool", e));
            }
        };
        // SAFETY: valid create info.
        let pipeline_cache =
            match unsafe { device.create_pipeline_cache(&vk::PipelineCacheCreateInfo::default(), None) } {
                Ok(cache) => cache,
                Err(e) => {
                    // SAFETY: the pool and the allocator are the only objects made from the device.
                    unsafe { device.destroy_command_pool(command_pool, None) };
                    drop(allocator);
                    // SAFETY: as above, both are gone.
                    unsafe { device.destroy_device(None) };
                    return Err(Error::vulkan("vkCreatePipelineCache", e));
                }
            };

        let driver = driver_string(&instance, physical_device, &properties);
        let info = DeviceInfo {
            name,
            kind: device_kind_name(properties.device_type).to_string(),
            driver,
            api_version: version_string(properties.api_version),
            timestamp_period_ns: properties.limits.timestamp_period,
            timestamp_valid_bits,
            max_image_dimension_2d: properties.limits.max_image_dimension2_d,
            max_push_constants_size: properties.limits.max_push_constants_size,
            max_color_attachments: properties.limits.max_color_attachments,
            max_anisotropy,
            device_local_bytes: {
                // SAFETY: a query on a physical device of this instance.
                let memory = unsafe { instance.get_physical_device_memory_properties(physical_device) };
                memory.memory_heaps[..memory.memory_heap_count as usize]
                    .iter()
                    .filter(|h| h.flags.contains(vk::MemoryHeapFlags::DEVICE_LOCAL))
                    .map(|h| h.size)
                    .max()
                    .unwrap_or(0)
            },
            is_cpu: properties.device_type == vk::PhysicalDeviceType::CPU,
            validation: options.validate,
        };
        let debug_utils_device =
            debug_utils_instance.as_ref().map(|_| ext::debug_utils::Device::new(&instance, &device));
        log::info!("using '{}' ({}, {}), Vulkan {}", info.name, info.kind, info.driver, info.api_version);
        let context = Context {
            entry,
            instance,
            physical_device,
            device,
            queue,
            queue_family,
            allocator: ManuallyDrop::new(Mutex::new(allocator)),
            command_pool,
            pipeline_cache,
            info,
            debug_utils_instance,
            debug_utils_device,
            messenger,
            log,
            labels: Mutex::new(LabelLog::default()),
            objects_created: AtomicUsize::new(0),
            objects_named: AtomicUsize::new(0),
            live: AtomicUsize::new(0),
            creations: AtomicUsize::new(0),
            fail_countdown: AtomicUsize::new(0),
            lose_countdown: AtomicUsize::new(0),
            fail_as_out_of_memory: AtomicBool::new(false),
        };
        // The objects made here, outside the gpu layer's creation helpers.
        context.set_name(context.device.handle(), "waterline device");
        context.set_name(context.queue, "graphics queue");
        context.set_name(context.command_pool, "command pool");
        context.set_name(context.pipeline_cache, "pipeline cache");
        Ok(context)
    }

    /// The device's debug utils functions, when the instance has the extension.
    pub(super) fn debug_utils_device(&self) -> Option<&ext::debug_utils::Device> {
        self.debug_utils_device.as_ref()
    }

    /// Sets the Vulkan debug name of an object, so that validation messages
    /// and captures say which image or buffer they are about.
    ///
    /// Every object the gpu layer makes is named here, and counted
    /// (`naming_counts`), with or without the extension.
    pub fn set_name<H: vk::Handle>(&self, handle: H, name: &str) {
        if name.is_empty() {
            log::warn!("a {:?} was given an empty debug name", H::TYPE);
        } else {
            self.objects_named.fetch_add(1, Ordering::Relaxed);
        }
        if let Some(utils) = &self.debug_utils_device {
            let name = CString::new(name.replace('\0', " ")).unwrap_or_default();
            let info = vk::DebugUtilsObjectNameInfoEXT::default().object_handle(handle).object_name(&name);
            // SAFETY: the handle belongs to this device. Naming is advisory: a
            // failure is not an error of the renderer.
            if let Err(e) = unsafe { utils.set_debug_utils_object_name(&info) } {
                log::debug!("vkSetDebugUtilsObjectNameEXT for '{}' failed: {e}", name.to_string_lossy());
            }
        }
    }

    /// Validation errors reported since the context was created.
    pub fn validation_errors(&self) -> Vec<String> {
        self.log.errors()
    }

    /// Fails if the validation layer reported any error.
    pub fn check_validation(&self) -> Result<()> {
        let errors = self.validation_errors();
        match errors.first() {
            None => Ok(()),
            Some(first) => Err(Error::Validation(errors.len(), first.clone())),
        }
    }

    pub fn wait_idle(&self) -> Result<()> {
        // SAFETY: the device is alive.
        unsafe { self.device.device_wait_idle() }.vk("vkDeviceWaitIdle")
    }

    /// Allocations that gpu-allocator holds.
    pub fn live_allocations(&self) -> usize {
        self.allocator().generate_report().allocations.len()
    }

    /// The allocator; a poisoned lock is taken over (its state is only a
    /// list of blocks, which a panic elsewhere does not corrupt).
    fn allocator(&self) -> MutexGuard<'_, Allocator> {
        self.allocator.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Allocates memory through gpu-allocator; give it back with `free`.
    pub(crate) fn allocate(&self, desc: &AllocationCreateDesc) -> Result<Allocation> {
        self.creating("allocation", desc.name)?;
        let allocation =
            self.allocator().allocate(desc).map_err(|source| Error::Allocation { name: desc.name.into(), source })?;
        self.object_made();
        Ok(allocation)
    }

    /// Frees an allocation made by `allocate` (a null one is ignored).
    pub(crate) fn free(&self, allocation: Allocation) {
        if allocation.is_null() {
            return;
        }
        // A failure here means the allocation was not the allocator's; there
        // is nothing left to free.
        let _ = self.allocator().free(allocation);
        self.object_freed();
    }
}

/// gpu-allocator's debug settings: leaks are always reported (at warn, when
/// the allocator drops with the context); the rest only when its log level
/// would show it, as it costs time (a backtrace per allocation).
fn allocator_debug_settings() -> AllocatorDebugSettings {
    let debug = log::log_enabled!(target: "gpu_allocator", log::Level::Debug);
    let trace = log::log_enabled!(target: "gpu_allocator", log::Level::Trace);
    let mut settings = AllocatorDebugSettings::default();
    settings.log_memory_information = debug;
    settings.log_leaks_on_shutdown = true;
    settings.store_stack_traces = debug;
    settings.log_allocations = trace;
    settings.log_frees = trace;
    settings.log_stack_traces = false;
    settings
}

fn driver_string(
    instance: &ash::Instance,
    pd: vk::PhysicalDevice,
    properties: &vk::PhysicalDeviceProperties,
) -> String {
    let mut driver = vk::PhysicalDeviceDriverProperties::default();
    let mut properties2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
    // SAFETY: Vulkan 1.2 instance; the chained struct lives through the call.
    unsafe { instance.get_physical_device_properties2(pd, &mut properties2) };
    let name = driver.driver_name_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let info = driver.driver_info_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    if name.is_empty() {
        format!("driver version {:#x}", properties.driver_version)
    } else if info.is_empty() {
        name
    } else {
        format!("{name} {info}")
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        // Documented order: wait idle, then the pipeline cache, pools, allocator, device, messenger, instance.
        // SAFETY: every object made through the gpu layer holds a handle to
        // the context, so all of them have been destroyed by now.
        unsafe {
            let _ = self.device.device_wait_idle();
            self.device.destroy_pipeline_cache(self.pipeline_cache, None);
            self.device.destroy_command_pool(self.command_pool, None);
            ManuallyDrop::drop(&mut self.allocator);
            self.device.destroy_device(None);
            if let Some(utils) = &self.debug_utils_instance {
                if self.messenger != vk::DebugUtilsMessengerEXT::null() {
                    utils.destroy_debug_utils_messenger(self.messenger, None);
                }
            }
            self.instance.destroy_instance(None);
        }
        self.log.closed.store(true, Ordering::Release);
    }
}
