/* cubicbrdf GPU ISA helper: compile SPIR-V pipelines on a Vulkan device and print what the driver made.
 *
 * Built at run time by cubicbrdf.gpu_isa (cc pipeline_stats.c -lvulkan) and run with the Vulkan ICD
 * and RADV_FORCE_FAMILY set in its own environment (Mesa RADV's null device: the production ACO
 * compiler for an AMD GPU that is not there). Reads jobs from stdin, one a line:
 *
 *     comp SHADER.spv BINDINGS
 *     frag SHADER.spv VERTEX.spv BINDINGS
 *
 * BINDINGS is "-" or a comma-separated list of set-0 descriptors "BINDING:KIND" with KIND one of
 * ubo, ssbo, sampler (a combined image sampler). Each pipeline is created with
 * VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR | ..._CAPTURE_INTERNAL_REPRESENTATIONS_BIT_KHR
 * (VK_KHR_pipeline_executable_properties); for each job one line of JSON goes to stdout:
 *
 *     {"executables": [{"name": ..., "description": ..., "stages": BITS, "subgroup_size": N,
 *                       "statistics": {NAME: VALUE, ...}, "assembly": TEXT}, ...]}
 *
 * or {"error": TEXT}. The first line printed, before any job, is {"device": NAME, "driver": INFO}.
 * Before each job a line "cubicbrdf-job N" goes to stderr, so that what the driver writes there
 * (ACO_DEBUG=perfinfo: its cost model's resource usage) can be told apart by job.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <vulkan/vulkan.h>

#define MAX_BINDINGS 16

static VkDevice device;
static PFN_vkGetPipelineExecutablePropertiesKHR get_properties;
static PFN_vkGetPipelineExecutableStatisticsKHR get_statistics;
static PFN_vkGetPipelineExecutableInternalRepresentationsKHR get_representations;

static void json_string(const char *s) {
    putchar('"');
    for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
        if (*p == '"' || *p == '\\') printf("\\%c", *p);
        else if (*p == '\n') fputs("\\n", stdout);
        else if (*p == '\t') fputs("\\t", stdout);
        else if (*p < 0x20) printf("\\u%04x", *p);
        else putchar(*p);
    }
    putchar('"');
}

static void error_line(const char *what, VkResult result) {
    char text[256];
    snprintf(text, sizeof text, "%s failed (VkResult %d)", what, (int)result);
    fputs("{\"error\": ", stdout);
    json_string(text);
    fputs("}\n", stdout);
    fflush(stdout);
}

static void *read_file(const char *path, size_t *size) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    void *data = n > 0 ? malloc((size_t)n) : NULL;
    if (data && fread(data, 1, (size_t)n, f) != (size_t)n) { free(data); data = NULL; }
    fclose(f);
    *size = (size_t)n;
    return data;
}

static VkShaderModule shader_module(const char *path) {
    size_t size = 0;
    void *code = read_file(path, &size);
    if (!code || size % 4) { free(code); return VK_NULL_HANDLE; }
    VkShaderModuleCreateInfo info = {VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, NULL, 0, size, code};
    VkShaderModule module = VK_NULL_HANDLE;
    if (vkCreateShaderModule(device, &info, NULL, &module) != VK_SUCCESS) module = VK_NULL_HANDLE;
    free(code);
    return module;
}

/* "0:ubo,1:sampler" -> layout bindings visible to every stage; -1 on a bad list. */
static int parse_bindings(const char *text, VkDescriptorSetLayoutBinding *out) {
    if (strcmp(text, "-") == 0) return 0;
    int count = 0;
    char copy[512];
    snprintf(copy, sizeof copy, "%s", text);
    for (char *item = strtok(copy, ","); item; item = strtok(NULL, ",")) {
        unsigned binding;
        char kind[16];
        if (count == MAX_BINDINGS || sscanf(item, "%u:%15s", &binding, kind) != 2) return -1;
        VkDescriptorType type;
        if (strcmp(kind, "ubo") == 0) type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        else if (strcmp(kind, "ssbo") == 0) type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        else if (strcmp(kind, "sampler") == 0) type = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        else return -1;
        out[count++] = (VkDescriptorSetLayoutBinding){binding, type, 1, VK_SHADER_STAGE_ALL, NULL};
    }
    return count;
}

static void print_executables(VkPipeline pipeline) {
    VkPipelineInfoKHR info = {VK_STRUCTURE_TYPE_PIPELINE_INFO_KHR, NULL, pipeline};
    uint32_t count = 0;
    VkResult r = get_properties(device, &info, &count, NULL);
    if (r != VK_SUCCESS) { error_line("vkGetPipelineExecutablePropertiesKHR", r); return; }
    VkPipelineExecutablePropertiesKHR *props = calloc(count, sizeof *props);
    for (uint32_t i = 0; i < count; ++i) props[i].sType = VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_PROPERTIES_KHR;
    get_properties(device, &info, &count, props);
    fputs("{\"executables\": [", stdout);
    for (uint32_t e = 0; e < count; ++e) {
        VkPipelineExecutableInfoKHR exe = {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_INFO_KHR, NULL, pipeline, e};
        printf("%s{\"name\": ", e ? ", " : "");
        json_string(props[e].name);
        fputs(", \"description\": ", stdout);
        json_string(props[e].description);
        printf(", \"stages\": %u, \"subgroup_size\": %u, \"statistics\": {", (unsigned)props[e].stages,
               props[e].subgroupSize);
        uint32_t n_stats = 0;
        get_statistics(device, &exe, &n_stats, NULL);
        VkPipelineExecutableStatisticKHR *stats = calloc(n_stats ? n_stats : 1, sizeof *stats);
        for (uint32_t i = 0; i < n_stats; ++i) stats[i].sType = VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_STATISTIC_KHR;
        get_statistics(device, &exe, &n_stats, stats);
        for (uint32_t i = 0; i < n_stats; ++i) {
            if (i) fputs(", ", stdout);
            json_string(stats[i].name);
            switch (stats[i].format) {
            case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_BOOL32_KHR: printf(": %s", stats[i].value.b32 ? "true" : "false"); break;
            case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_INT64_KHR: printf(": %lld", (long long)stats[i].value.i64); break;
            case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_UINT64_KHR: printf(": %llu", (unsigned long long)stats[i].value.u64); break;
            default: printf(": %.17g", stats[i].value.f64); break;
            }
        }
        free(stats);
        fputs("}, \"assembly\": ", stdout);
        uint32_t n_reps = 0;
        get_representations(device, &exe, &n_reps, NULL);
        VkPipelineExecutableInternalRepresentationKHR *reps = calloc(n_reps ? n_reps : 1, sizeof *reps);
        for (uint32_t i = 0; i < n_reps; ++i) reps[i].sType = VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_INTERNAL_REPRESENTATION_KHR;
        get_representations(device, &exe, &n_reps, reps);  /* sizes only */
        int found = 0;
        for (uint32_t i = 0; i < n_reps; ++i) {
            if (strcmp(reps[i].name, "Assembly") != 0) continue;
            reps[i].pData = calloc(reps[i].dataSize + 1, 1);
            found = 1;
        }
        get_representations(device, &exe, &n_reps, reps);
        for (uint32_t i = 0; i < n_reps; ++i) {
            if (reps[i].pData) { json_string(reps[i].pData); free(reps[i].pData); }
        }
        if (!found) fputs("null", stdout);
        free(reps);
        fputs("}", stdout);
    }
    fputs("]}\n", stdout);
    fflush(stdout);
    free(props);
}

static VkPipelineLayout pipeline_layout(const char *bindings, VkDescriptorSetLayout *set_layout) {
    VkDescriptorSetLayoutBinding list[MAX_BINDINGS];
    int n = parse_bindings(bindings, list);
    if (n < 0) return VK_NULL_HANDLE;
    VkDescriptorSetLayoutCreateInfo set_info = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, NULL, 0,
                                                (uint32_t)n, list};
    if (vkCreateDescriptorSetLayout(device, &set_info, NULL, set_layout) != VK_SUCCESS) return VK_NULL_HANDLE;
    VkPipelineLayoutCreateInfo info = {VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, NULL, 0, 1, set_layout, 0, NULL};
    VkPipelineLayout layout = VK_NULL_HANDLE;
    if (vkCreatePipelineLayout(device, &info, NULL, &layout) != VK_SUCCESS) return VK_NULL_HANDLE;
    return layout;
}

static const VkPipelineCreateFlags CAPTURE = VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR |
                                             VK_PIPELINE_CREATE_CAPTURE_INTERNAL_REPRESENTATIONS_BIT_KHR;

static void compute_job(const char *spv, const char *bindings) {
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkPipelineLayout layout = pipeline_layout(bindings, &set_layout);
    VkShaderModule module = shader_module(spv);
    if (!layout || !module) { error_line("reading the SPIR-V or making the pipeline layout", VK_ERROR_UNKNOWN); return; }
    VkComputePipelineCreateInfo info = {
        VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO, NULL, CAPTURE,
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, NULL, 0, VK_SHADER_STAGE_COMPUTE_BIT, module, "main", NULL},
        layout, VK_NULL_HANDLE, -1};
    VkPipeline pipeline;
    VkResult r = vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &info, NULL, &pipeline);
    if (r != VK_SUCCESS) error_line("vkCreateComputePipelines", r);
    else { print_executables(pipeline); vkDestroyPipeline(device, pipeline, NULL); }
    vkDestroyShaderModule(device, module, NULL);
    vkDestroyPipelineLayout(device, layout, NULL);
    vkDestroyDescriptorSetLayout(device, set_layout, NULL);
}

static void fragment_job(const char *spv, const char *vertex_spv, const char *bindings) {
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkPipelineLayout layout = pipeline_layout(bindings, &set_layout);
    VkShaderModule frag = shader_module(spv), vert = shader_module(vertex_spv);
    if (!layout || !frag || !vert) { error_line("reading the SPIR-V or making the pipeline layout", VK_ERROR_UNKNOWN); return; }
    /* one RGBA32F colour attachment, as the GL bench's framebuffer */
    VkAttachmentDescription colour = {0, VK_FORMAT_R32G32B32A32_SFLOAT, VK_SAMPLE_COUNT_1_BIT,
                                      VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_STORE,
                                      VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_DONT_CARE,
                                      VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkAttachmentReference ref = {0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass = {0, VK_PIPELINE_BIND_POINT_GRAPHICS, 0, NULL, 1, &ref, NULL, NULL, 0, NULL};
    VkRenderPassCreateInfo rp_info = {VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO, NULL, 0, 1, &colour, 1, &subpass, 0, NULL};
    VkRenderPass render_pass;
    VkResult r = vkCreateRenderPass(device, &rp_info, NULL, &render_pass);
    if (r != VK_SUCCESS) { error_line("vkCreateRenderPass", r); return; }
    VkPipelineShaderStageCreateInfo stages[2] = {
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, NULL, 0, VK_SHADER_STAGE_VERTEX_BIT, vert, "main", NULL},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, NULL, 0, VK_SHADER_STAGE_FRAGMENT_BIT, frag, "main", NULL}};
    VkPipelineVertexInputStateCreateInfo vertex_input = {VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo assembly = {VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO, NULL, 0,
                                                       VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, VK_FALSE};
    VkViewport viewport = {0, 0, 512, 512, 0, 1};
    VkRect2D scissor = {{0, 0}, {512, 512}};
    VkPipelineViewportStateCreateInfo viewport_state = {VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, NULL, 0,
                                                        1, &viewport, 1, &scissor};
    VkPipelineRasterizationStateCreateInfo raster = {VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = VK_CULL_MODE_NONE;
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample = {VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineColorBlendAttachmentState blend = {0};
    blend.colorWriteMask = 0xf;
    VkPipelineColorBlendStateCreateInfo blend_state = {VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend_state.attachmentCount = 1;
    blend_state.pAttachments = &blend;
    VkGraphicsPipelineCreateInfo info = {VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    info.flags = CAPTURE;
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &vertex_input;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport_state;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pColorBlendState = &blend_state;
    info.layout = layout;
    info.renderPass = render_pass;
    info.basePipelineIndex = -1;
    VkPipeline pipeline;
    r = vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &info, NULL, &pipeline);
    if (r != VK_SUCCESS) error_line("vkCreateGraphicsPipelines", r);
    else { print_executables(pipeline); vkDestroyPipeline(device, pipeline, NULL); }
    vkDestroyRenderPass(device, render_pass, NULL);
    vkDestroyShaderModule(device, frag, NULL);
    vkDestroyShaderModule(device, vert, NULL);
    vkDestroyPipelineLayout(device, layout, NULL);
    vkDestroyDescriptorSetLayout(device, set_layout, NULL);
}

int main(void) {
    VkApplicationInfo app = {VK_STRUCTURE_TYPE_APPLICATION_INFO, NULL, "cubicbrdf-gpu-isa", 1, NULL, 0, VK_API_VERSION_1_2};
    VkInstanceCreateInfo instance_info = {VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, NULL, 0, &app, 0, NULL, 0, NULL};
    VkInstance instance;
    VkResult r = vkCreateInstance(&instance_info, NULL, &instance);
    if (r != VK_SUCCESS) { error_line("vkCreateInstance", r); return 1; }
    uint32_t count = 1;
    VkPhysicalDevice physical;
    r = vkEnumeratePhysicalDevices(instance, &count, &physical);
    if ((r != VK_SUCCESS && r != VK_INCOMPLETE) || count == 0) { error_line("vkEnumeratePhysicalDevices (no device)", r); return 1; }
    VkPhysicalDeviceDriverProperties driver = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceProperties2 props = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver};
    vkGetPhysicalDeviceProperties2(physical, &props);

    float priority = 1.0f;
    VkDeviceQueueCreateInfo queue = {VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO, NULL, 0, 0, 1, &priority};
    VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR feature = {
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR, NULL, VK_TRUE};
    const char *extensions[] = {VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME};
    VkDeviceCreateInfo device_info = {VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &feature, 0, 1, &queue, 0, NULL, 1, extensions, NULL};
    r = vkCreateDevice(physical, &device_info, NULL, &device);
    if (r != VK_SUCCESS) { error_line("vkCreateDevice with VK_KHR_pipeline_executable_properties", r); return 1; }
    get_properties = (PFN_vkGetPipelineExecutablePropertiesKHR)vkGetDeviceProcAddr(device, "vkGetPipelineExecutablePropertiesKHR");
    get_statistics = (PFN_vkGetPipelineExecutableStatisticsKHR)vkGetDeviceProcAddr(device, "vkGetPipelineExecutableStatisticsKHR");
    get_representations = (PFN_vkGetPipelineExecutableInternalRepresentationsKHR)vkGetDeviceProcAddr(
        device, "vkGetPipelineExecutableInternalRepresentationsKHR");
    if (!get_properties || !get_statistics || !get_representations) {
        error_line("vkGetDeviceProcAddr of the pipeline-executable functions", VK_ERROR_EXTENSION_NOT_PRESENT);
        return 1;
    }
    fputs("{\"device\": ", stdout);
    json_string(props.properties.deviceName);
    fputs(", \"driver\": ", stdout);
    json_string(driver.driverInfo);
    fputs("}\n", stdout);
    fflush(stdout);

    char line[4096];
    for (int job = 0; fgets(line, sizeof line, stdin); ++job) {
        fprintf(stderr, "cubicbrdf-job %d\n", job);
        fflush(stderr);
        char kind[8], a[1024], b[1024], c[1024];
        int n = sscanf(line, "%7s %1023s %1023s %1023s", kind, a, b, c);
        if (n == 3 && strcmp(kind, "comp") == 0) compute_job(a, b);
        else if (n == 4 && strcmp(kind, "frag") == 0) fragment_job(a, b, c);
        else error_line("parsing the job line", VK_ERROR_UNKNOWN);
    }
    vkDestroyDevice(device, NULL);
    vkDestroyInstance(instance, NULL);
    return 0;
}
