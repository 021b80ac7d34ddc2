#include "renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

// SPIR-V embedded at build time by glslangValidator --vn (see demo/CMakeLists.txt).
#include "mesh.frag.spv.h"
#include "mesh.vert.spv.h"

VkFormat pick_depth_format(const VulkanContext& ctx) {
  const VkFormat candidates[] = {VK_FORMAT_D32_SFLOAT, VK_FORMAT_D24_UNORM_S8_UINT, VK_FORMAT_D16_UNORM};
  for (VkFormat f : candidates) {
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(ctx.physical_device, f, &props);
    if (props.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) return f;
  }
  std::fprintf(stderr, "lrc-demo: no depth format supported\n");
  std::exit(1);
}

static VkRenderPass create_render_pass(VkDevice device, VkFormat color_format, VkFormat depth_format,
                                       VkImageLayout final_layout) {
  VkAttachmentDescription attachments[2] = {};
  attachments[0].format = color_format;
  attachments[0].samples = VK_SAMPLE_COUNT_1_BIT;
  attachments[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  attachments[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  attachments[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachments[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  attachments[0].finalLayout = final_layout;
  attachments[1].format = depth_format;
  attachments[1].samples = VK_SAMPLE_COUNT_1_BIT;
  attachments[1].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  attachments[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[1].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachments[1].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[1].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  attachments[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;

  VkAttachmentReference color_ref = {0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkAttachmentReference depth_ref = {1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass = {};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &color_ref;
  subpass.pDepthStencilAttachment = &depth_ref;

  // In: the previous frame's depth writes (a shared depth buffer) and the swapchain
  // acquire (waited at COLOR_ATTACHMENT_OUTPUT) happen before our writes.
  // Out: colour writes before a transfer read (read-back) or presentation.
  VkSubpassDependency deps[2] = {};
  deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  deps[0].dstSubpass = 0;
  deps[0].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                         VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                         VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  deps[0].srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                         VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                         VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                          VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                          VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT;
  deps[1].srcSubpass = 0;
  deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  if (final_layout == VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL) {
    deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  } else {
    deps[1].dstStageMask = VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT;
    deps[1].dstAccessMask = 0;
  }

  VkRenderPassCreateInfo info = {VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  info.attachmentCount = 2;
  info.pAttachments = attachments;
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  info.dependencyCount = 2;
  info.pDependencies = deps;
  VkRenderPass pass = VK_NULL_HANDLE;
  VK_CHECK(vkCreateRenderPass(device, &info, nullptr, &pass));
  return pass;
}

static VkPipeline create_mesh_pipeline(VkDevice device, VkRenderPass pass, VkPipelineLayout layout,
                                       VkShaderModule vs, VkShaderModule fs, VkPolygonMode polygon_mode) {
  VkPipelineShaderStageCreateInfo stages[2] = {};
  stages[0].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vs;
  stages[0].pName = "main";
  stages[1].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = fs;
  stages[1].pName = "main";

  VkVertexInputBindingDescription bindings[2] = {
      {0, sizeof(gpu::DrawVertex), VK_VERTEX_INPUT_RATE_VERTEX},
      {1, sizeof(gpu::SurfaceVertex), VK_VERTEX_INPUT_RATE_VERTEX}};
  VkVertexInputAttributeDescription attributes[4] = {
      {LRC_LOCATION_POSITION, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(gpu::DrawVertex, position)},
      {LRC_LOCATION_NORMAL, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(gpu::DrawVertex, normal)},
      {LRC_LOCATION_SURFACE, 1, VK_FORMAT_R32G32B32A32_SFLOAT, 0},
      {LRC_LOCATION_UV, 1, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(gpu::SurfaceVertex, u)}};
  VkPipelineVertexInputStateCreateInfo vertex_input = {
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vertex_input.vertexBindingDescriptionCount = 2;
  vertex_input.pVertexBindingDescriptions = bindings;
  vertex_input.vertexAttributeDescriptionCount = 4;
  vertex_input.pVertexAttributeDescriptions = attributes;

  VkPipelineInputAssemblyStateCreateInfo input_assembly = {
      VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  input_assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo viewport = {VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster = {
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = polygon_mode;
  // Assets are CCW-outward; the projection flips y for Vulkan, which keeps CCW front-facing.
  raster.cullMode = polygon_mode == VK_POLYGON_MODE_FILL ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
  raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample = {
      VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo depth = {VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = VK_TRUE;
  depth.depthWriteEnable = VK_TRUE;
  depth.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
  VkPipelineColorBlendAttachmentState blend_attachment = {};
  blend_attachment.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                    VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  VkPipelineColorBlendStateCreateInfo blend = {VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend.attachmentCount = 1;
  blend.pAttachments = &blend_attachment;
  VkDynamicState dynamic_states[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic = {VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = 2;
  dynamic.pDynamicStates = dynamic_states;

  VkGraphicsPipelineCreateInfo info = {VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = &vertex_input;
  info.pInputAssemblyState = &input_assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &blend;
  info.pDynamicState = &dynamic;
  info.layout = layout;
  info.renderPass = pass;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VK_CHECK(vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
  return pipeline;
}

void create_renderer(const VulkanContext& ctx, Renderer& renderer, VkFormat color_format,
                     VkImageLayout final_layout) {
  renderer.color_format = color_format;
  renderer.depth_format = pick_depth_format(ctx);
  renderer.render_pass = create_render_pass(ctx.device, color_format, renderer.depth_format, final_layout);
  VkPushConstantRange range = {VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                               sizeof(gpu::MeshConstants)};
  VkDescriptorSetLayoutBinding binding = {LRC_BINDING_BASE_COLOR, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                          1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo set_info = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set_info.bindingCount = 1;
  set_info.pBindings = &binding;
  VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &set_info, nullptr, &renderer.set_layout));
  VkPipelineLayoutCreateInfo layout_info = {VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &renderer.set_layout;
  layout_info.pushConstantRangeCount = 1;
  layout_info.pPushConstantRanges = &range;
  VK_CHECK(vkCreatePipelineLayout(ctx.device, &layout_info, nullptr, &renderer.layout));
  VkShaderModule vs = create_shader_module(ctx.device, mesh_vert_spv, sizeof(mesh_vert_spv));
  VkShaderModule fs = create_shader_module(ctx.device, mesh_frag_spv, sizeof(mesh_frag_spv));
  renderer.solid =
      create_mesh_pipeline(ctx.device, renderer.render_pass, renderer.layout, vs, fs, VK_POLYGON_MODE_FILL);
  if (ctx.fill_mode_non_solid)
    renderer.wireframe =
        create_mesh_pipeline(ctx.device, renderer.render_pass, renderer.layout, vs, fs, VK_POLYGON_MODE_LINE);
  vkDestroyShaderModule(ctx.device, vs, nullptr);
  vkDestroyShaderModule(ctx.device, fs, nullptr);
  const uint8_t white[4] = {255, 255, 255, 255};
  create_texture(ctx, renderer, renderer.white, white, 1, 1, true, true);
}

void create_texture(const VulkanContext& ctx, const Renderer& renderer, Texture& texture, const uint8_t* rgba,
                    uint32_t width, uint32_t height, bool repeat_u, bool repeat_v) {
  const VkFormat format = VK_FORMAT_R8G8B8A8_SRGB;
  create_image(ctx, texture.image, width, height, format,
               VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_IMAGE_ASPECT_COLOR_BIT);
  Buffer staging;
  const VkDeviceSize bytes = VkDeviceSize(width) * height * 4;
  create_buffer(ctx, staging, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  std::memcpy(staging.data, rgba, size_t(bytes));

  VkCommandBufferAllocateInfo alloc = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = ctx.command_pool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, &cmd));
  VkCommandBufferBeginInfo begin = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
  VkImageMemoryBarrier barrier = {VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.image = texture.image.image;
  barrier.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  barrier.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  barrier.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  barrier.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr,
                       0, nullptr, 1, &barrier);
  VkBufferImageCopy region = {};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {width, height, 1};
  vkCmdCopyBufferToImage(cmd, staging.buffer, texture.image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                         &region);
  barrier.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  barrier.newLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, 0, 0,
                       nullptr, 0, nullptr, 1, &barrier);
  VK_CHECK(vkEndCommandBuffer(cmd));
  VkSubmitInfo submit = {VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  VK_CHECK(vkQueueSubmit(ctx.queue, 1, &submit, VK_NULL_HANDLE));
  VK_CHECK(vkQueueWaitIdle(ctx.queue));
  vkFreeCommandBuffers(ctx.device, ctx.command_pool, 1, &cmd);
  destroy_buffer(ctx, staging);

  VkSamplerCreateInfo sampler = {VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sampler.magFilter = VK_FILTER_LINEAR;
  sampler.minFilter = VK_FILTER_LINEAR;
  sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  sampler.addressModeU = repeat_u ? VK_SAMPLER_ADDRESS_MODE_REPEAT : VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  sampler.addressModeV = repeat_v ? VK_SAMPLER_ADDRESS_MODE_REPEAT : VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  sampler.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  sampler.maxLod = 0.0f;
  VK_CHECK(vkCreateSampler(ctx.device, &sampler, nullptr, &texture.sampler));

  VkDescriptorPoolSize pool_size = {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1};
  VkDescriptorPoolCreateInfo pool = {VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool.maxSets = 1;
  pool.poolSizeCount = 1;
  pool.pPoolSizes = &pool_size;
  VK_CHECK(vkCreateDescriptorPool(ctx.device, &pool, nullptr, &texture.pool));
  VkDescriptorSetAllocateInfo set_alloc = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  set_alloc.descriptorPool = texture.pool;
  set_alloc.descriptorSetCount = 1;
  set_alloc.pSetLayouts = &renderer.set_layout;
  VK_CHECK(vkAllocateDescriptorSets(ctx.device, &set_alloc, &texture.set));
  VkDescriptorImageInfo image_info = {texture.sampler, texture.image.view,
                                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkWriteDescriptorSet write = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  write.dstSet = texture.set;
  write.dstBinding = LRC_BINDING_BASE_COLOR;
  write.descriptorCount = 1;
  write.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  write.pImageInfo = &image_info;
  vkUpdateDescriptorSets(ctx.device, 1, &write, 0, nullptr);
}

void destroy_texture(const VulkanContext& ctx, Texture& texture) {
  if (texture.pool) vkDestroyDescriptorPool(ctx.device, texture.pool, nullptr);  // frees the set
  if (texture.sampler) vkDestroySampler(ctx.device, texture.sampler, nullptr);
  destroy_image(ctx, texture.image);
  texture = Texture{};
}

void destroy_renderer(const VulkanContext& ctx, Renderer& renderer) {
  destroy_texture(ctx, renderer.white);
  if (renderer.wireframe) vkDestroyPipeline(ctx.device, renderer.wireframe, nullptr);
  if (renderer.solid) vkDestroyPipeline(ctx.device, renderer.solid, nullptr);
  if (renderer.layout) vkDestroyPipelineLayout(ctx.device, renderer.layout, nullptr);
  if (renderer.set_layout) vkDestroyDescriptorSetLayout(ctx.device, renderer.set_layout, nullptr);
  if (renderer.render_pass) vkDestroyRenderPass(ctx.device, renderer.render_pass, nullptr);
  renderer = Renderer{};
}

void create_mesh_buffers(const VulkanContext& ctx, MeshBuffers& mesh, const uint32_t* indices,
                         uint32_t index_count, const gpu::SurfaceVertex* surface, uint32_t vertex_count) {
  mesh.index_count = index_count;
  mesh.vertex_count = vertex_count;
  create_buffer(ctx, mesh.indices, sizeof(uint32_t) * index_count, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  std::memcpy(mesh.indices.data, indices, sizeof(uint32_t) * index_count);
  create_buffer(ctx, mesh.surface, sizeof(gpu::SurfaceVertex) * vertex_count,
                VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  std::memcpy(mesh.surface.data, surface, sizeof(gpu::SurfaceVertex) * vertex_count);
  for (Buffer& b : mesh.vertices) {
    create_buffer(ctx, b, sizeof(gpu::DrawVertex) * vertex_count, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    std::memset(b.data, 0, sizeof(gpu::DrawVertex) * vertex_count);
  }
}

void destroy_mesh_buffers(const VulkanContext& ctx, MeshBuffers& mesh) {
  destroy_texture(ctx, mesh.texture);
  destroy_buffer(ctx, mesh.indices);
  destroy_buffer(ctx, mesh.surface);
  for (Buffer& b : mesh.vertices) destroy_buffer(ctx, b);
  mesh = MeshBuffers{};
}

VkFramebuffer create_framebuffer(const VulkanContext& ctx, const Renderer& renderer, VkImageView color,
                                 VkImageView depth, VkExtent2D extent) {
  VkImageView views[2] = {color, depth};
  VkFramebufferCreateInfo info = {VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  info.renderPass = renderer.render_pass;
  info.attachmentCount = 2;
  info.pAttachments = views;
  info.width = extent.width;
  info.height = extent.height;
  info.layers = 1;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  VK_CHECK(vkCreateFramebuffer(ctx.device, &info, nullptr, &framebuffer));
  return framebuffer;
}

void create_ground(const VulkanContext& ctx, MeshBuffers& ground, float cx, float cz, float radius,
                   float floor_y, float fx, float fz) {
  const int rings = 24, segments = 72;
  std::vector<gpu::DrawVertex> vertices;
  std::vector<gpu::SurfaceVertex> surface;
  std::vector<uint32_t> indices;
  float outer = 2.2f * radius;
  fx = std::max(fx, 0.05f * radius);
  fz = std::max(fz, 0.05f * radius);
  for (int r = 0; r <= rings; ++r) {
    float u = float(r) / rings;
    float rad = outer * u * u;  // denser near the centre, where the shadow is
    for (int s = 0; s < (r == 0 ? 1 : segments); ++s) {
      float a = 6.2831853f * s / segments;
      float x = rad * std::cos(a), z = rad * std::sin(a);
      // Soft elliptical contact shadow under the footprint; fade over the outer 45%.
      float e = std::sqrt((x / fx) * (x / fx) + (z / fz) * (z / fz));
      float shadow = std::exp(-0.9f * e * e);
      float fade = std::clamp((rad / outer - 0.55f) / 0.45f, 0.0f, 1.0f);
      vertices.push_back({{cx + x, floor_y, cz + z}, {0, 1, 0}});
      surface.push_back({0.0f, 1.0f, shadow, fade * fade * (3 - 2 * fade)});
    }
  }
  // Fan around the centre, then quads; all CCW seen from above (+y).
  for (int s = 0; s < segments; ++s)
    indices.insert(indices.end(), {0u, uint32_t(1 + (s + 1) % segments), uint32_t(1 + s)});
  for (int r = 1; r < rings; ++r) {
    uint32_t inner = 1 + (r - 1) * segments, outer_ring = 1 + r * segments;
    for (int s = 0; s < segments; ++s) {
      uint32_t a = inner + s, b = inner + (s + 1) % segments, c = outer_ring + (s + 1) % segments,
               d = outer_ring + s;
      indices.insert(indices.end(), {a, b, c, a, c, d});
    }
  }
  create_mesh_buffers(ctx, ground, indices.data(), uint32_t(indices.size()), surface.data(),
                      uint32_t(vertices.size()));
  for (Buffer& b : ground.vertices)
    std::memcpy(b.data, vertices.data(), sizeof(gpu::DrawVertex) * vertices.size());
  ground.is_static = true;
}

static void draw_mesh(VkCommandBuffer cmd, const Renderer& renderer, const MeshBuffers& mesh, int frame) {
  const VkDescriptorSet set = mesh.texture.set ? mesh.texture.set : renderer.white.set;
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, renderer.layout, 0, 1, &set, 0, nullptr);
  VkBuffer buffers[2] = {mesh.vertices[frame].buffer, mesh.surface.buffer};
  VkDeviceSize offsets[2] = {0, 0};
  vkCmdBindVertexBuffers(cmd, 0, 2, buffers, offsets);
  vkCmdBindIndexBuffer(cmd, mesh.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexed(cmd, mesh.index_count, 1, 0, 0, 0);
}

void record_mesh_pass(VkCommandBuffer cmd, const Renderer& renderer, VkFramebuffer framebuffer,
                      VkExtent2D extent, const MeshBuffers& mesh, const MeshBuffers* ground, int frame,
                      const gpu::MeshConstants& constants, bool wireframe) {
  VkClearValue clears[2] = {};
  std::memcpy(clears[0].color.float32, renderer.clear_color, sizeof(renderer.clear_color));
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo begin = {VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  begin.renderPass = renderer.render_pass;
  begin.framebuffer = framebuffer;
  begin.renderArea.extent = extent;
  begin.clearValueCount = 2;
  begin.pClearValues = clears;
  vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
  VkViewport viewport = {0, 0, float(extent.width), float(extent.height), 0, 1};
  VkRect2D scissor = {{0, 0}, extent};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  vkCmdPushConstants(cmd, renderer.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                     sizeof(constants), &constants);
  bool wire = wireframe && renderer.wireframe;
  if (ground && ground->index_count && !wire) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, renderer.solid);
    draw_mesh(cmd, renderer, *ground, frame);
  }
  if (mesh.index_count) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, wire ? renderer.wireframe : renderer.solid);
    draw_mesh(cmd, renderer, mesh, frame);
  }
  vkCmdEndRenderPass(cmd);
}
