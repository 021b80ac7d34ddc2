#include "vulkan_context.h"

#include <cstring>
#include <vector>

const char* vk_result_string(VkResult result) {
  switch (result) {
#define CASE(x) \
  case x:       \
    return #x;
    CASE(VK_SUCCESS)
    CASE(VK_NOT_READY)
    CASE(VK_TIMEOUT)
    CASE(VK_INCOMPLETE)
    CASE(VK_SUBOPTIMAL_KHR)
    CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    CASE(VK_ERROR_INITIALIZATION_FAILED)
    CASE(VK_ERROR_DEVICE_LOST)
    CASE(VK_ERROR_MEMORY_MAP_FAILED)
    CASE(VK_ERROR_LAYER_NOT_PRESENT)
    CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    CASE(VK_ERROR_SURFACE_LOST_KHR)
    CASE(VK_ERROR_OUT_OF_DATE_KHR)
#undef CASE
    default:
      return "VkResult (other)";
  }
}

static VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT /*types*/,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                     void* user) {
  ValidationStats* stats = static_cast<ValidationStats*>(user);
  const char* level = "info";
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    level = "ERROR";
    if (stats) stats->errors++;
  } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    level = "WARNING";
    if (stats) stats->warnings++;
  }
  std::fprintf(stderr, "lrc-demo: validation %s: %s\n", level, data->pMessage ? data->pMessage : "");
  return VK_FALSE;
}

static bool has_layer(const char* name) {
  uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  for (const VkLayerProperties& l : layers)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

static bool has_instance_extension(const char* name) {
  uint32_t count = 0;
  vkEnumerateInstanceExtensionProperties(nullptr, &count, nullptr);
  std::vector<VkExtensionProperties> extensions(count);
  vkEnumerateInstanceExtensionProperties(nullptr, &count, extensions.data());
  for (const VkExtensionProperties& e : extensions)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

bool create_instance(VulkanContext& ctx, const char* const* extensions, uint32_t extension_count,
                     bool want_validation, ValidationStats* stats, char* error, size_t error_size) {
  ctx.stats = stats;
  uint32_t api = 0;
  if (vkEnumerateInstanceVersion(&api) != VK_SUCCESS || api < VK_API_VERSION_1_2) {
    std::snprintf(error, error_size,
                  "the Vulkan loader does not support Vulkan 1.2 (is a Vulkan driver installed?)");
    return false;
  }
  std::vector<const char*> instance_extensions(extensions, extensions + extension_count);
  std::vector<const char*> layers;
  const char* validation_layer = "VK_LAYER_KHRONOS_validation";
  // The layer may also come from VK_INSTANCE_LAYERS; install the messenger then as well.
  const char* env_layers = std::getenv("VK_INSTANCE_LAYERS");
  bool env_validation = env_layers && std::strstr(env_layers, validation_layer);
  if (want_validation) {
    if (has_layer(validation_layer)) {
      layers.push_back(validation_layer);
    } else if (!env_validation) {
      std::fprintf(stderr, "lrc-demo: warning: %s not installed, running without validation\n",
                   validation_layer);
    }
  }
  ctx.validation = !layers.empty() || env_validation;
  bool debug_utils = ctx.validation && has_instance_extension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  if (debug_utils) instance_extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);

  VkApplicationInfo app = {VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "lrc-demo";
  app.apiVersion = VK_API_VERSION_1_2;
  VkDebugUtilsMessengerCreateInfoEXT messenger_info = {
      VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger_info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = debug_callback;
  messenger_info.pUserData = stats;

  VkInstanceCreateInfo info = {VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  info.enabledLayerCount = uint32_t(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = uint32_t(instance_extensions.size());
  info.ppEnabledExtensionNames = instance_extensions.data();
  if (debug_utils) info.pNext = &messenger_info;  // also catches instance creation messages
  // With the layer enabled by us, also run synchronization validation (hazards between
  // frames in flight, the render pass dependencies, the read-back copy).
  VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features = {VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;
  if (!layers.empty()) {
    features.pNext = info.pNext;
    info.pNext = &features;
  }
  VkResult result = vkCreateInstance(&info, nullptr, &ctx.instance);
  if (result != VK_SUCCESS) {
    std::snprintf(error, error_size, "vkCreateInstance failed: %s", vk_result_string(result));
    ctx.instance = VK_NULL_HANDLE;
    return false;
  }
  if (debug_utils) {
    auto create = (PFN_vkCreateDebugUtilsMessengerEXT)vkGetInstanceProcAddr(ctx.instance,
                                                                            "vkCreateDebugUtilsMessengerEXT");
    if (create) create(ctx.instance, &messenger_info, nullptr, &ctx.messenger);
  }
  return true;
}

bool create_device(VulkanContext& ctx, VkSurfaceKHR surface, char* error, size_t error_size) {
  uint32_t count = 0;
  vkEnumeratePhysicalDevices(ctx.instance, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  vkEnumeratePhysicalDevices(ctx.instance, &count, devices.data());
  // Prefer a discrete GPU, then integrated, then anything (lavapipe is a CPU device).
  int best_score = -1;
  for (VkPhysicalDevice pd : devices) {
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(pd, &props);
    if (props.apiVersion < VK_API_VERSION_1_2) continue;
    uint32_t family_count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &family_count, nullptr);
    std::vector<VkQueueFamilyProperties> families(family_count);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &family_count, families.data());
    for (uint32_t f = 0; f < family_count; ++f) {
      if (!(families[f].queueFlags & VK_QUEUE_GRAPHICS_BIT)) continue;
      if (surface) {
        VkBool32 present = VK_FALSE;
        vkGetPhysicalDeviceSurfaceSupportKHR(pd, f, surface, &present);
        if (!present) continue;
      }
      int score = props.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU     ? 3
                  : props.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ? 2
                                                                               : 1;
      if (score > best_score) {
        best_score = score;
        ctx.physical_device = pd;
        ctx.queue_family = f;
      }
      break;
    }
  }
  if (!ctx.physical_device) {
    std::snprintf(error, error_size, "no Vulkan 1.2 device with a graphics%s queue (%u devices found)",
                  surface ? "+present" : "", count);
    return false;
  }
  vkGetPhysicalDeviceProperties(ctx.physical_device, &ctx.properties);
  vkGetPhysicalDeviceMemoryProperties(ctx.physical_device, &ctx.memory_properties);
  VkPhysicalDeviceFeatures supported;
  vkGetPhysicalDeviceFeatures(ctx.physical_device, &supported);
  VkPhysicalDeviceFeatures features = {};
  ctx.fill_mode_non_solid = supported.fillModeNonSolid == VK_TRUE;
  features.fillModeNonSolid = supported.fillModeNonSolid;

  float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info = {VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = ctx.queue_family;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;
  const char* swapchain_ext = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
  VkDeviceCreateInfo info = {VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue_info;
  info.pEnabledFeatures = &features;
  if (surface) {
    info.enabledExtensionCount = 1;
    info.ppEnabledExtensionNames = &swapchain_ext;
  }
  VkResult result = vkCreateDevice(ctx.physical_device, &info, nullptr, &ctx.device);
  if (result != VK_SUCCESS) {
    std::snprintf(error, error_size, "vkCreateDevice failed on %s: %s", ctx.properties.deviceName,
                  vk_result_string(result));
    ctx.device = VK_NULL_HANDLE;
    return false;
  }
  vkGetDeviceQueue(ctx.device, ctx.queue_family, 0, &ctx.queue);
  VkCommandPoolCreateInfo pool_info = {VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool_info.queueFamilyIndex = ctx.queue_family;
  VK_CHECK(vkCreateCommandPool(ctx.device, &pool_info, nullptr, &ctx.command_pool));
  return true;
}

void destroy_context(VulkanContext& ctx) {
  if (ctx.device) {
    vkDeviceWaitIdle(ctx.device);
    if (ctx.command_pool) vkDestroyCommandPool(ctx.device, ctx.command_pool, nullptr);
    vkDestroyDevice(ctx.device, nullptr);
  }
  if (ctx.messenger) {
    auto destroy = (PFN_vkDestroyDebugUtilsMessengerEXT)vkGetInstanceProcAddr(
        ctx.instance, "vkDestroyDebugUtilsMessengerEXT");
    if (destroy) destroy(ctx.instance, ctx.messenger, nullptr);
  }
  if (ctx.instance) vkDestroyInstance(ctx.instance, nullptr);
  ctx = VulkanContext{};
}

static uint32_t find_memory_type(const VulkanContext& ctx, uint32_t type_bits, VkMemoryPropertyFlags required,
                                 VkMemoryPropertyFlags preferred) {
  for (int pass = 0; pass < 2; ++pass) {
    VkMemoryPropertyFlags want = pass == 0 ? required | preferred : required;
    for (uint32_t i = 0; i < ctx.memory_properties.memoryTypeCount; ++i)
      if ((type_bits & (1u << i)) && (ctx.memory_properties.memoryTypes[i].propertyFlags & want) == want)
        return i;
  }
  std::fprintf(stderr, "lrc-demo: no suitable Vulkan memory type\n");
  std::exit(1);
}

void create_buffer(const VulkanContext& ctx, Buffer& buffer, VkDeviceSize size, VkBufferUsageFlags usage,
                   bool prefer_cached) {
  VkBufferCreateInfo info = {VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  VK_CHECK(vkCreateBuffer(ctx.device, &info, nullptr, &buffer.buffer));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx.device, buffer.buffer, &req);
  VkMemoryAllocateInfo alloc = {VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = find_memory_type(
      ctx, req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
      prefer_cached ? VK_MEMORY_PROPERTY_HOST_CACHED_BIT : 0);
  VK_CHECK(vkAllocateMemory(ctx.device, &alloc, nullptr, &buffer.memory));
  VK_CHECK(vkBindBufferMemory(ctx.device, buffer.buffer, buffer.memory, 0));
  VK_CHECK(vkMapMemory(ctx.device, buffer.memory, 0, size, 0, &buffer.data));
  buffer.size = size;
}

void destroy_buffer(const VulkanContext& ctx, Buffer& buffer) {
  if (buffer.buffer) vkDestroyBuffer(ctx.device, buffer.buffer, nullptr);
  if (buffer.memory) vkFreeMemory(ctx.device, buffer.memory, nullptr);
  buffer = Buffer{};
}

VkImageView create_image_view(VkDevice device, VkImage image, VkFormat format, VkImageAspectFlags aspect) {
  VkImageViewCreateInfo info = {VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  info.image = image;
  info.viewType = VK_IMAGE_VIEW_TYPE_2D;
  info.format = format;
  info.subresourceRange = {aspect, 0, 1, 0, 1};
  VkImageView view = VK_NULL_HANDLE;
  VK_CHECK(vkCreateImageView(device, &info, nullptr, &view));
  return view;
}

void create_image(const VulkanContext& ctx, Image& image, uint32_t width, uint32_t height, VkFormat format,
                  VkImageUsageFlags usage, VkImageAspectFlags aspect) {
  VkImageCreateInfo info = {VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {width, height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = usage;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VK_CHECK(vkCreateImage(ctx.device, &info, nullptr, &image.image));
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(ctx.device, image.image, &req);
  VkMemoryAllocateInfo alloc = {VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = find_memory_type(ctx, req.memoryTypeBits, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  VK_CHECK(vkAllocateMemory(ctx.device, &alloc, nullptr, &image.memory));
  VK_CHECK(vkBindImageMemory(ctx.device, image.image, image.memory, 0));
  image.view = create_image_view(ctx.device, image.image, format, aspect);
}

void destroy_image(const VulkanContext& ctx, Image& image) {
  if (image.view) vkDestroyImageView(ctx.device, image.view, nullptr);
  if (image.image) vkDestroyImage(ctx.device, image.image, nullptr);
  if (image.memory) vkFreeMemory(ctx.device, image.memory, nullptr);
  image = Image{};
}

VkShaderModule create_shader_module(VkDevice device, const uint32_t* code, size_t size_bytes) {
  VkShaderModuleCreateInfo info = {VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = size_bytes;
  info.pCode = code;
  VkShaderModule module = VK_NULL_HANDLE;
  VK_CHECK(vkCreateShaderModule(device, &info, nullptr, &module));
  return module;
}
