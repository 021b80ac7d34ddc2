// Vulkan instance/device, debug messenger and the few resource helpers the demo needs.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdio>
#include <cstdlib>

const char* vk_result_string(VkResult result);

// Any failing Vulkan call after start-up is fatal for a demo: say what and where, exit non-zero.
#define VK_CHECK(call)                                                                                     \
  do {                                                                                                     \
    VkResult vk_check_result_ = (call);                                                                    \
    if (vk_check_result_ != VK_SUCCESS) {                                                                  \
      std::fprintf(stderr, "lrc-demo: %s failed: %s (%s:%d)\n", #call, vk_result_string(vk_check_result_), \
                   __FILE__, __LINE__);                                                                    \
      std::exit(1);                                                                                        \
    }                                                                                                      \
  } while (0)

constexpr int kFramesInFlight = 2;

// Validation messages of warning or error severity seen by the debug messenger.
struct ValidationStats {
  int warnings = 0;
  int errors = 0;
};

struct VulkanContext {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  uint32_t queue_family = 0;
  VkQueue queue = VK_NULL_HANDLE;
  VkCommandPool command_pool = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties memory_properties = {};
  VkPhysicalDeviceProperties properties = {};
  bool fill_mode_non_solid = false;  // wireframe available
  bool validation = false;           // VK_LAYER_KHRONOS_validation enabled
  ValidationStats* stats = nullptr;  // owned by the caller, filled by the messenger
};

// Creates the instance (with `extensions`, e.g. GLFW's surface extensions; none when
// headless). `want_validation`: enable the Khronos layer when installed (a warning is
// printed when it is missing). Returns false with a message in `error` on failure.
bool create_instance(VulkanContext& ctx, const char* const* extensions, uint32_t extension_count,
                     bool want_validation, ValidationStats* stats, char* error, size_t error_size);
// Picks a device with a graphics queue (that can present to `surface` unless it is
// null), creates the device, queue and command pool.
bool create_device(VulkanContext& ctx, VkSurfaceKHR surface, char* error, size_t error_size);
void destroy_context(VulkanContext& ctx);

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* data = nullptr;  // persistently mapped (host-visible coherent)
  VkDeviceSize size = 0;
};
// Host-visible, host-coherent, persistently mapped. `prefer_cached` for read-back buffers.
void create_buffer(const VulkanContext& ctx, Buffer& buffer, VkDeviceSize size, VkBufferUsageFlags usage,
                   bool prefer_cached = false);
void destroy_buffer(const VulkanContext& ctx, Buffer& buffer);

struct Image {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
};
void create_image(const VulkanContext& ctx, Image& image, uint32_t width, uint32_t height, VkFormat format,
                  VkImageUsageFlags usage, VkImageAspectFlags aspect);
void destroy_image(const VulkanContext& ctx, Image& image);

VkImageView create_image_view(VkDevice device, VkImage image, VkFormat format, VkImageAspectFlags aspect);
VkShaderModule create_shader_module(VkDevice device, const uint32_t* code, size_t size_bytes);
