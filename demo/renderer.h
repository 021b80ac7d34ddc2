// Render pass + mesh pipelines, per-mesh GPU buffers, command recording.
#pragma once

#include "vulkan_context.h"

#include "../shaders/shared_layout.h"

// A sampled RGBA8 sRGB texture and the descriptor set that binds it (set 0).
struct Texture {
  Image image;
  VkSampler sampler = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
};

struct Renderer {
  VkFormat color_format = VK_FORMAT_UNDEFINED;
  VkFormat depth_format = VK_FORMAT_UNDEFINED;
  VkRenderPass render_pass = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;  // set 0: the base-colour texture
  VkPipelineLayout layout = VK_NULL_HANDLE;
  Texture white;  // 1x1 white: what meshes without a texture bind
  VkPipeline solid = VK_NULL_HANDLE;
  VkPipeline wireframe = VK_NULL_HANDLE;  // null when fillModeNonSolid is unsupported
  float clear_color[4] = {0, 0, 0, 1};    // linear
};

// `final_layout`: PRESENT_SRC_KHR for a swapchain, TRANSFER_SRC_OPTIMAL for read-back.
void create_renderer(const VulkanContext& ctx, Renderer& renderer, VkFormat color_format,
                     VkImageLayout final_layout);
void destroy_renderer(const VulkanContext& ctx, Renderer& renderer);
VkFormat pick_depth_format(const VulkanContext& ctx);

// Uploads `rgba` (width * height RGBA8, sRGB-encoded) into a sampled image (waits for
// the copy) and makes its descriptor set; `repeat_*`: REPEAT, else CLAMP_TO_EDGE.
void create_texture(const VulkanContext& ctx, const Renderer& renderer, Texture& texture, const uint8_t* rgba,
                    uint32_t width, uint32_t height, bool repeat_u, bool repeat_v);
void destroy_texture(const VulkanContext& ctx, Texture& texture);

// A posed mesh on the GPU: static indices and surface attributes, one vertex buffer
// per frame in flight that PoseJob writes while the GPU may still read the other one,
// and optionally its own base-colour texture (else the renderer's white texel).
struct MeshBuffers {
  Buffer indices;
  Texture texture;  // set == VK_NULL_HANDLE: none
  Buffer surface;   // gpu::SurfaceVertex per vertex
  Buffer vertices[kFramesInFlight];
  uint32_t index_count = 0;
  uint32_t vertex_count = 0;
  bool is_static = false;  // ground: vertices written once, same in every frame
};
void create_mesh_buffers(const VulkanContext& ctx, MeshBuffers& mesh, const uint32_t* indices,
                         uint32_t index_count, const gpu::SurfaceVertex* surface, uint32_t vertex_count);
void destroy_mesh_buffers(const VulkanContext& ctx, MeshBuffers& mesh);

// A ground disc at height floor_y under a character (framing sphere centre/radius)
// with a contact shadow under its footprint (xz half extents around the centre).
void create_ground(const VulkanContext& ctx, MeshBuffers& ground, float centre_x, float centre_z,
                   float radius, float floor_y, float footprint_x, float footprint_z);

// Begins the render pass on `framebuffer`, draws the character from vertices[frame]
// (wireframe if asked and supported) and the ground (solid, skipped in wireframe), ends the pass.
void record_mesh_pass(VkCommandBuffer cmd, const Renderer& renderer, VkFramebuffer framebuffer,
                      VkExtent2D extent, const MeshBuffers& mesh, const MeshBuffers* ground, int frame,
                      const gpu::MeshConstants& constants, bool wireframe);

VkFramebuffer create_framebuffer(const VulkanContext& ctx, const Renderer& renderer, VkImageView color,
                                 VkImageView depth, VkExtent2D extent);
