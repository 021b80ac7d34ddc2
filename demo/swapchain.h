// Window swapchain with its depth buffer and framebuffers; recreated on resize.
#pragma once

#include "renderer.h"

#include <vector>

struct Swapchain {
  VkSwapchainKHR swapchain = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent = {0, 0};
  std::vector<VkImage> images;
  std::vector<VkImageView> views;
  std::vector<VkFramebuffer> framebuffers;
  std::vector<VkSemaphore> render_done;  // one per image: presentation waits on it
  Image depth;
};

// Surface format the renderer must be created with (prefers an sRGB BGRA/RGBA format).
VkSurfaceFormatKHR pick_surface_format(const VulkanContext& ctx, VkSurfaceKHR surface);
// (Re)creates for a framebuffer of width x height pixels; the old swapchain is retired.
void create_swapchain(const VulkanContext& ctx, const Renderer& renderer, VkSurfaceKHR surface,
                      VkSurfaceFormatKHR format, uint32_t width, uint32_t height, Swapchain& swapchain);
void destroy_swapchain(const VulkanContext& ctx, Swapchain& swapchain);
