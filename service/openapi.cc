#include "service/openapi.h"

#include "service/openapi_document.h"

namespace vertiplan::service {

std::string_view OpenApiDocument() {
  return std::string_view(generated::kOpenApiJson,
                          sizeof(generated::kOpenApiJson) - 1);
}

}  // namespace vertiplan::service
