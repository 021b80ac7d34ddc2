#include "swapchain.h"

#include <algorithm>

VkSurfaceFormatKHR pick_surface_format(const VulkanContext& ctx, VkSurfaceKHR surface) {
  uint32_t count = 0;
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical_device, surface, &count, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(count);
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical_device, surface, &count, formats.data()));
  for (const VkSurfaceFormatKHR& f : formats)
    if ((f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB) &&
        f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR)
      return f;
  if (count == 0) {
    std::fprintf(stderr, "lrc-demo: the surface reports no formats\n");
    std::exit(1);
  }
  return formats[0];
}

static void destroy_views(const VulkanContext& ctx, Swapchain& s) {
  for (VkFramebuffer fb : s.framebuffers) vkDestroyFramebuffer(ctx.device, fb, nullptr);
  for (VkImageView v : s.views) vkDestroyImageView(ctx.device, v, nullptr);
  for (VkSemaphore sem : s.render_done) vkDestroySemaphore(ctx.device, sem, nullptr);
  destroy_image(ctx, s.depth);
  s.framebuffers.clear();
  s.views.clear();
  s.render_done.clear();
  s.images.clear();
}

void create_swapchain(const VulkanContext& ctx, const Renderer& renderer, VkSurfaceKHR surface,
                      VkSurfaceFormatKHR format, uint32_t width, uint32_t height, Swapchain& s) {
  VkSurfaceCapabilitiesKHR caps;
  VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx.physical_device, surface, &caps));
  VkExtent2D extent = caps.currentExtent;
  if (extent.width == UINT32_MAX) {
    extent.width = std::clamp(width, caps.minImageExtent.width, caps.maxImageExtent.width);
    extent.height = std::clamp(height, caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  uint32_t image_count = caps.minImageCount + 1;
  if (caps.maxImageCount && image_count > caps.maxImageCount) image_count = caps.maxImageCount;
  VkCompositeAlphaFlagBitsKHR alpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                                          ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                                          : VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR;

  VkSwapchainKHR old = s.swapchain;
  destroy_views(ctx, s);
  VkSwapchainCreateInfoKHR info = {VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = surface;
  info.minImageCount = image_count;
  info.imageFormat = format.format;
  info.imageColorSpace = format.colorSpace;
  info.imageExtent = extent;
  info.imageArrayLayers = 1;
  info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = alpha;
  info.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always supported; vsync
  info.clipped = VK_TRUE;
  info.oldSwapchain = old;
  VK_CHECK(vkCreateSwapchainKHR(ctx.device, &info, nullptr, &s.swapchain));
  if (old) vkDestroySwapchainKHR(ctx.device, old, nullptr);
  s.format = format.format;
  s.extent = extent;

  uint32_t count = 0;
  VK_CHECK(vkGetSwapchainImagesKHR(ctx.device, s.swapchain, &count, nullptr));
  s.images.resize(count);
  VK_CHECK(vkGetSwapchainImagesKHR(ctx.device, s.swapchain, &count, s.images.data()));
  create_image(ctx, s.depth, extent.width, extent.height, renderer.depth_format,
               VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
  for (VkImage image : s.images) {
    VkImageView view = create_image_view(ctx.device, image, format.format, VK_IMAGE_ASPECT_COLOR_BIT);
    s.views.push_back(view);
    s.framebuffers.push_back(create_framebuffer(ctx, renderer, view, s.depth.view, extent));
    VkSemaphoreCreateInfo sem_info = {VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore sem = VK_NULL_HANDLE;
    VK_CHECK(vkCreateSemaphore(ctx.device, &sem_info, nullptr, &sem));
    s.render_done.push_back(sem);
  }
}

void destroy_swapchain(const VulkanContext& ctx, Swapchain& s) {
  destroy_views(ctx, s);
  if (s.swapchain) vkDestroySwapchainKHR(ctx.device, s.swapchain, nullptr);
  s = Swapchain{};
}
